#include "io/las_point_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/las_format.hpp"

namespace sspc::io {
namespace {

constexpr std::size_t kDescriptorSize = 192;
constexpr std::size_t kDescriptorName = 4;
constexpr std::size_t kDescriptorNameBytes = 32;
constexpr std::uint8_t kOptionScale = 1u << 3;

LasFieldSlot whole(const char* name, ScalarType type, std::uint16_t offset) {
  return {make_attribute_field(name, type), offset, 0, 0};
}

LasFieldSlot bit_field(const char* name, std::uint16_t offset, std::uint8_t shift, std::uint8_t bits) {
  return {make_attribute_field(name, ScalarType::U8), offset, shift, bits};
}

void add_colour(std::vector<LasFieldSlot>& s, std::uint16_t at) {
  s.push_back(whole("red", ScalarType::U16, at));
  s.push_back(whole("green", ScalarType::U16, at + 2));
  s.push_back(whole("blue", ScalarType::U16, at + 4));
}

std::vector<LasFieldSlot> legacy_slots(std::uint8_t f) {
  std::vector<LasFieldSlot> s{
      whole("intensity", ScalarType::U16, 12),
      bit_field("return_number", 14, 0, 3),
      bit_field("number_of_returns", 14, 3, 3),
      bit_field("scan_direction", 14, 6, 1),
      bit_field("edge_of_flight_line", 14, 7, 1),
      bit_field("classification", 15, 0, 5),
      bit_field("synthetic", 15, 5, 1),
      bit_field("key_point", 15, 6, 1),
      bit_field("withheld", 15, 7, 1),
      whole("scan_angle", ScalarType::I8, 16),
      whole("user_data", ScalarType::U8, 17),
      whole("point_source_id", ScalarType::U16, 18),
  };
  if (f == 1 || f >= 3) s.push_back(whole("gps_time", ScalarType::F64, 20));
  if (f == 2) add_colour(s, 20);
  if (f == 3 || f == 5) add_colour(s, 28);
  return s;
}

std::vector<LasFieldSlot> extended_slots(std::uint8_t f) {
  std::vector<LasFieldSlot> s{
      whole("intensity", ScalarType::U16, 12),
      bit_field("return_number", 14, 0, 4),
      bit_field("number_of_returns", 14, 4, 4),
      bit_field("synthetic", 15, 0, 1),
      bit_field("key_point", 15, 1, 1),
      bit_field("withheld", 15, 2, 1),
      bit_field("overlap", 15, 3, 1),
      bit_field("scanner_channel", 15, 4, 2),
      bit_field("scan_direction", 15, 6, 1),
      bit_field("edge_of_flight_line", 15, 7, 1),
      whole("classification", ScalarType::U8, 16),
      whole("user_data", ScalarType::U8, 17),
      whole("scan_angle", ScalarType::I16, 18),
      whole("point_source_id", ScalarType::U16, 20),
      whole("gps_time", ScalarType::F64, 22),
  };
  if (f == 7 || f == 8 || f == 10) add_colour(s, 30);
  if (f == 8 || f == 10) s.push_back(whole("nir", ScalarType::U16, 36));
  return s;
}

}  // namespace

std::vector<LasFieldSlot> las_standard_slots(std::uint8_t point_format) {
  if (point_format > kLasMaxPointFormat) return {};
  return point_format <= 5 ? legacy_slots(point_format) : extended_slots(point_format);
}

bool las_has_wave_packets(std::uint8_t f) { return f == 4 || f == 5 || f == 9 || f == 10; }

std::uint8_t las_format_without_waves(std::uint8_t f) {
  switch (f) {
    case 4: return 1;
    case 5: return 3;
    case 9: return 6;
    case 10: return 8;
    default: return f;
  }
}

std::vector<LasFieldSlot> las_extra_slots(std::span<const std::uint8_t> descriptors,
                                          std::uint16_t first_offset, std::uint16_t record_length,
                                          const std::vector<LasFieldSlot>& standard, const std::string& name) {
  const auto fail = [&](const std::string& what) {
    throw Error(ErrorCode::Corrupted, name + ": extra bytes: " + what);
  };
  if (descriptors.size() % kDescriptorSize != 0) {
    fail("the description record of " + std::to_string(descriptors.size()) +
         " bytes is not a whole number of 192-byte descriptors");
  }
  std::vector<LasFieldSlot> slots;
  std::size_t at = first_offset;
  for (std::size_t d = 0; d < descriptors.size() / kDescriptorSize; ++d) {
    const std::uint8_t* p = descriptors.data() + d * kDescriptorSize;
    const std::uint8_t type = p[2];
    const std::uint8_t options = p[3];
    const char* raw_name = reinterpret_cast<const char*>(p + kDescriptorName);
    const std::string label(raw_name, strnlen(raw_name, kDescriptorNameBytes));
    if (type > 30) fail("descriptor " + std::to_string(d) + " (\"" + label + "\") has the unknown data type " + std::to_string(type));
    // Types 11-30 (deprecated since LAS 1.4 R14, still written) are arrays
    // of 2 or 3 values of type 1-10: one field per value.
    const std::size_t count = type == 0 ? 1 : static_cast<std::size_t>((type - 1) / 10 + 1);
    const auto base = static_cast<ScalarType>(type == 0 ? 1 : (type - 1) % 10 + 1);
    const std::size_t width = type == 0 ? options : count * scalar_size(base);
    if (at + width > record_length) {
      fail("descriptor " + std::to_string(d) + " (\"" + label + "\") ends at record byte " +
           std::to_string(at + width) + ", past the record length " + std::to_string(record_length));
    }
    if (type == 0) {
      for (std::size_t b = 0; b < width; ++b) {
        const std::string n = "extra_" + std::to_string(at + b);
        slots.push_back({AttributeField{n, ScalarType::U8, AttributeKind::Categorical},
                         static_cast<std::uint16_t>(at + b), 0, 0});
      }
    } else {
      const std::string stem = label.empty() ? "extra_" + std::to_string(at) : label;
      for (std::size_t k = 0; k < count; ++k) {
        const std::string n = count == 1 ? stem : stem + "_" + std::to_string(k);
        LasFieldSlot s{make_attribute_field(n, base), static_cast<std::uint16_t>(at + k * scalar_size(base)), 0, 0};
        // A scaled integer is a measurement: it may be coded within a step.
        if (options & kOptionScale) s.field.kind = AttributeKind::Continuous;
        slots.push_back(std::move(s));
      }
    }
    at += width;
  }
  // Bytes no descriptor covers are kept as undocumented ones.
  for (; at < record_length; ++at) {
    slots.push_back({AttributeField{"extra_" + std::to_string(at), ScalarType::U8, AttributeKind::Categorical},
                     static_cast<std::uint16_t>(at), 0, 0});
  }
  std::vector<std::string> taken{"x", "y", "z"};
  for (const LasFieldSlot& s : standard) taken.push_back(s.field.name);
  for (LasFieldSlot& s : slots) {
    while (std::find(taken.begin(), taken.end(), s.field.name) != taken.end()) s.field.name = "extra_" + s.field.name;
    taken.push_back(s.field.name);
  }
  std::vector<AttributeField> fields;
  for (const LasFieldSlot& s : slots) fields.push_back(s.field);
  try {
    check_unique_names(fields, name);
  } catch (const Error& e) {
    fail(e.what());
  }
  return slots;
}

std::vector<std::uint8_t> las_extra_bytes_descriptors(const std::vector<AttributeField>& fields) {
  std::vector<std::uint8_t> out(fields.size() * kDescriptorSize, 0);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    std::uint8_t* p = out.data() + i * kDescriptorSize;
    p[2] = static_cast<std::uint8_t>(fields[i].type);  // the LAS data types are ScalarType's codes
    std::memcpy(p + kDescriptorName, fields[i].name.data(),
                std::min(fields[i].name.size(), kDescriptorNameBytes));
  }
  return out;
}

namespace {

// `count` values of `width` bytes from `from` (`from_stride` bytes apart)
// to `to` (`to_stride` bytes apart): a column into records or back. A
// width known here copies as a move, not a call per value.
template <std::size_t W>
void copy_values(const std::uint8_t* from, std::size_t from_stride, std::uint8_t* to, std::size_t to_stride,
                 std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) std::memcpy(to + k * to_stride, from + k * from_stride, W);
}

void copy_strided(std::size_t width, const std::uint8_t* from, std::size_t from_stride, std::uint8_t* to,
                  std::size_t to_stride, std::size_t count) {
  switch (width) {
    case 1: copy_values<1>(from, from_stride, to, to_stride, count); break;
    case 2: copy_values<2>(from, from_stride, to, to_stride, count); break;
    case 4: copy_values<4>(from, from_stride, to, to_stride, count); break;
    case 8: copy_values<8>(from, from_stride, to, to_stride, count); break;
    default:
      for (std::size_t k = 0; k < count; ++k) std::memcpy(to + k * to_stride, from + k * from_stride, width);
  }
}

}  // namespace

void read_las_slots(const std::vector<LasFieldSlot>& slots, const std::uint8_t* records, std::size_t stride,
                    std::size_t count, AttributeTable& table) {
  if (count == 0) return;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const LasFieldSlot& s = slots[i];
    std::uint8_t* column = table.column(i).data();
    if (s.bits != 0) {
      const unsigned mask = (1u << s.bits) - 1;
      for (std::size_t row = 0; row < count; ++row)
        column[row] = static_cast<std::uint8_t>((records[row * stride + s.offset] >> s.shift) & mask);
    } else {
      const std::size_t w = scalar_size(s.field.type);
      copy_strided(w, records + s.offset, stride, column, w, count);
    }
  }
}

namespace {

// A misfit at `row`, if it comes before the one found so far (rows first,
// then slots: the order a point-by-point writer meets them in).
void note_misfit(std::optional<LasSlotMisfit>& first, std::size_t row, const LasFieldSlot& s, double v, double lo,
                 double hi) {
  if (first && first->row <= row) return;
  first = LasSlotMisfit{row, s.field.name + " " + std::to_string(v) + " does not fit its LAS field (" +
                                 std::to_string(lo) + ".." + std::to_string(hi) + ")"};
}

// Slot `s` of every record from `values` (one per row), converted to the
// slot's type; the first misfit goes to `first`. An integer field's value
// is whole already (`whole`), unless converted on the way.
void write_slot_values(const LasFieldSlot& s, std::span<const double> values, bool whole, std::size_t begin,
                       std::uint8_t* records, std::size_t stride, std::optional<LasSlotMisfit>& first) {
  const double hi = s.bits != 0 ? static_cast<double>((1u << s.bits) - 1) : scalar_max(s.field.type);
  const double lo = s.bits != 0 ? 0.0 : scalar_min(s.field.type);
  const bool rounds = is_integer(s.field.type) && !whole;
  const auto mask = static_cast<std::uint8_t>(((1u << s.bits) - 1) << s.shift);
  for (std::size_t k = 0; k < values.size(); ++k) {
    const std::size_t row = begin + k;
    const double v = values[k];
    const double r = rounds ? std::nearbyint(v) : v;
    if (!(r >= lo && r <= hi)) {
      note_misfit(first, row, s, v, lo, hi);
      return;  // later rows of this slot come after this misfit
    }
    std::uint8_t* at = records + row * stride + s.offset;
    if (s.bits != 0) {
      *at = static_cast<std::uint8_t>((*at & ~mask) | ((static_cast<unsigned>(r) << s.shift) & mask));
    } else {
      store_scalar(s.field.type, at, r);
    }
  }
}

// A bit field from a column of bytes, as decoders and readers give them:
// no detour through doubles.
void write_byte_bits(const LasFieldSlot& s, const std::uint8_t* column, std::size_t begin, std::size_t end,
                     std::uint8_t* records, std::size_t stride, std::optional<LasSlotMisfit>& first) {
  const unsigned hi = (1u << s.bits) - 1;
  const auto mask = static_cast<std::uint8_t>(hi << s.shift);
  for (std::size_t row = begin; row < end; ++row) {
    const unsigned v = column[row];
    if (v > hi) {
      note_misfit(first, row, s, v, 0, hi);
      return;
    }
    std::uint8_t* at = records + row * stride + s.offset;
    *at = static_cast<std::uint8_t>((*at & ~mask) | (v << s.shift));
  }
}

}  // namespace

std::optional<LasSlotMisfit> write_las_slots(const std::vector<LasFieldSlot>& slots, const std::vector<int>& source,
                                             const AttributeTable& table, std::size_t begin, std::size_t end,
                                             std::uint8_t* records, std::size_t stride) {
  std::optional<LasSlotMisfit> first;
  if (begin >= end) return first;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (source[i] < 0) continue;
    const LasFieldSlot& s = slots[i];
    const auto f = static_cast<std::size_t>(source[i]);
    const AttributeField& from = table.fields()[f];
    if (s.bits == 0 && from.type == s.field.type) {
      const std::size_t w = scalar_size(s.field.type);
      copy_strided(w, table.column(f).data() + begin * w, w, records + begin * stride + s.offset, stride, end - begin);
      continue;
    }
    if (s.bits != 0 && from.type == ScalarType::U8 && !table.folded_value(f)) {
      write_byte_bits(s, table.column(f).data(), begin, end, records, stride, first);
      continue;
    }
    std::vector<double> values = table.column_values(f, begin, end - begin);
    bool whole = is_integer(from.type);
    // LAS 1.0-1.3 scan angles are whole degrees, 1.4's steps of 0.006°.
    // The types first: the name is compared only where they differ so.
    if (from.type == ScalarType::I8 && s.field.type == ScalarType::I16 && s.field.name == "scan_angle") {
      for (double& v : values) v /= 0.006;
      whole = false;
    }
    if (from.type == ScalarType::I16 && s.field.type == ScalarType::I8 && s.field.name == "scan_angle") {
      for (double& v : values) v *= 0.006;
      whole = false;
    }
    write_slot_values(s, values, whole, begin, records, stride, first);
  }
  return first;
}

}  // namespace sspc::io
