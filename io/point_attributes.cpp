#include "io/point_attributes.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <type_traits>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/order_in_place.hpp"

namespace sspc::io {
namespace {

struct TypeInfo {
  ScalarType type;
  std::size_t size;
  const char* name;
  double min, max;
};

constexpr double kU64Max = 18446744073709551615.0;
constexpr double kI64Max = 9223372036854775807.0;

constexpr std::array<TypeInfo, 10> kTypes{{
    {ScalarType::U8, 1, "uint8", 0, 255},
    {ScalarType::I8, 1, "int8", -128, 127},
    {ScalarType::U16, 2, "uint16", 0, 65535},
    {ScalarType::I16, 2, "int16", -32768, 32767},
    {ScalarType::U32, 4, "uint32", 0, 4294967295.0},
    {ScalarType::I32, 4, "int32", -2147483648.0, 2147483647.0},
    {ScalarType::U64, 8, "uint64", 0, kU64Max},
    {ScalarType::I64, 8, "int64", -kI64Max - 1, kI64Max},
    {ScalarType::F32, 4, "float32", -std::numeric_limits<float>::max(), std::numeric_limits<float>::max()},
    {ScalarType::F64, 8, "float64", -std::numeric_limits<double>::max(), std::numeric_limits<double>::max()},
}};

const TypeInfo& info(ScalarType type) {
  const auto i = static_cast<std::size_t>(type) - 1;
  if (i >= kTypes.size()) throw Error(ErrorCode::Internal, "attribute: unknown scalar type");
  return kTypes[i];
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// "PointSourceId" -> "point_source_id", "My Field" -> "my_field",
// "scan-angle" -> "scan_angle".
std::string snake_case(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (std::isupper(c)) {
      const bool after_lower = i > 0 && (std::islower(static_cast<unsigned char>(s[i - 1])) ||
                                         std::isdigit(static_cast<unsigned char>(s[i - 1])));
      const bool before_lower = i + 1 < s.size() && std::islower(static_cast<unsigned char>(s[i + 1])) &&
                                i > 0 && std::isupper(static_cast<unsigned char>(s[i - 1]));
      if ((after_lower || before_lower) && !out.empty() && out.back() != '_') out += '_';
      out += static_cast<char>(std::tolower(c));
    } else if (std::isalnum(c)) {
      out += static_cast<char>(c);
    } else if (!out.empty() && out.back() != '_') {
      out += '_';
    }
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? std::string("attribute") : out;
}

struct Alias {
  const char* spelled;  // snake_case form of a spelling
  const char* canonical;
};

// Spellings of PLY writers, PDAL (CamelCase, snake-cased first),
// CloudCompare ("scalar_" prefixes, stripped first) and PCL.
constexpr std::array<Alias, 24> kAliases{{
    {"reflectance", "intensity"},   {"remission", "intensity"},
    {"i", "intensity"},             {"r", "red"},
    {"g", "green"},                 {"b", "blue"},
    {"diffuse_red", "red"},         {"diffuse_green", "green"},
    {"diffuse_blue", "blue"},       {"infrared", "nir"},
    {"near_infrared", "nir"},       {"time", "gps_time"},
    {"gpstime", "gps_time"},        {"timestamp", "gps_time"},
    {"classification", "classification"}, {"class", "classification"},
    {"label", "classification"},    {"return_num", "return_number"},
    {"num_returns", "number_of_returns"}, {"scan_angle_rank", "scan_angle"},
    {"point_source", "point_source_id"},  {"user", "user_data"},
    {"channel", "scanner_channel"}, {"edge_of_flight", "edge_of_flight_line"},
}};

constexpr std::array<const char*, 7> kContinuous{"intensity", "red", "green", "blue", "nir", "gps_time", "scan_angle"};
constexpr std::array<const char*, 13> kCategorical{
    "classification", "return_number", "number_of_returns", "synthetic", "key_point", "withheld", "overlap",
    "scanner_channel", "scan_direction", "edge_of_flight_line", "user_data", "point_source_id", "scan_direction_flag"};

}  // namespace

std::size_t scalar_size(ScalarType type) { return info(type).size; }
const char* scalar_type_name(ScalarType type) { return info(type).name; }
bool is_integer(ScalarType type) { return type != ScalarType::F32 && type != ScalarType::F64; }
double scalar_min(ScalarType type) { return info(type).min; }
double scalar_max(ScalarType type) { return info(type).max; }

std::optional<ScalarType> scalar_type_from_code(std::uint8_t code) {
  if (code < 1 || code > kTypes.size()) return std::nullopt;
  return static_cast<ScalarType>(code);
}

std::optional<ScalarType> scalar_type_from_name(std::string_view name) {
  static constexpr std::array<std::pair<const char*, ScalarType>, 18> kNames{{
      {"char", ScalarType::I8},     {"uchar", ScalarType::U8},     {"short", ScalarType::I16},
      {"ushort", ScalarType::U16},  {"int", ScalarType::I32},      {"uint", ScalarType::U32},
      {"float", ScalarType::F32},   {"double", ScalarType::F64},   {"uint8", ScalarType::U8},
      {"int8", ScalarType::I8},     {"uint16", ScalarType::U16},   {"int16", ScalarType::I16},
      {"uint32", ScalarType::U32},  {"int32", ScalarType::I32},    {"uint64", ScalarType::U64},
      {"int64", ScalarType::I64},   {"float32", ScalarType::F32},  {"float64", ScalarType::F64},
  }};
  for (const auto& [n, t] : kNames)
    if (name == n) return t;
  return std::nullopt;
}

const char* attribute_kind_name(AttributeKind kind) {
  return kind == AttributeKind::Categorical ? "categorical" : "continuous";
}

std::string canonical_attribute_name(std::string_view spelled) {
  std::string s = lower(spelled);
  if (s.rfind("scalar_", 0) == 0 && s.size() > 7) spelled.remove_prefix(7);
  s = snake_case(spelled);
  for (const Alias& a : kAliases)
    if (s == a.spelled) return a.canonical;
  return s;
}

AttributeKind default_attribute_kind(std::string_view canonical, ScalarType type) {
  for (const char* n : kContinuous)
    if (canonical == n) return AttributeKind::Continuous;
  for (const char* n : kCategorical)
    if (canonical == n) return AttributeKind::Categorical;
  return is_integer(type) ? AttributeKind::Categorical : AttributeKind::Continuous;
}

AttributeField make_attribute_field(std::string_view spelled, ScalarType type) {
  AttributeField f;
  f.name = canonical_attribute_name(spelled);
  f.type = type;
  f.kind = default_attribute_kind(f.name, type);
  return f;
}

void check_unique_names(const std::vector<AttributeField>& fields, const std::string& where) {
  std::set<std::string> seen{"x", "y", "z", "nx", "ny", "nz"};
  for (const AttributeField& f : fields) {
    if (!seen.insert(f.name).second) {
      throw Error(ErrorCode::Corrupted,
                  where + ": two attributes are named \"" + f.name + "\" (after spelling is unified), or one is named as a coordinate");
    }
  }
}

void check_value(const AttributeField& field, double value, const std::string& where) {
  if (!std::isfinite(value)) {
    throw Error(ErrorCode::Corrupted, where + ": attribute \"" + field.name + "\" is not a finite number");
  }
  if (value < scalar_min(field.type) || value > scalar_max(field.type)) {
    throw Error(ErrorCode::Corrupted, where + ": attribute \"" + field.name + "\" value " +
                                                std::to_string(value) + " is outside the range of " +
                                                scalar_type_name(field.type));
  }
}

AttributeTable::AttributeTable(std::vector<AttributeField> fields) : fields_(std::move(fields)) {
  for (const AttributeField& f : fields_) {
    widths_.push_back(scalar_size(f.type));
    row_size_ += widths_.back();
  }
  columns_.resize(fields_.size());
  folded_.assign(fields_.size(), false);
}

std::optional<std::size_t> AttributeTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return i;
  return std::nullopt;
}

double load_scalar(ScalarType type, const std::uint8_t* p) {
  switch (type) {
    case ScalarType::U8: return p[0];
    case ScalarType::I8: return static_cast<std::int8_t>(p[0]);
    case ScalarType::U16: return load_le<std::uint16_t>(p);
    case ScalarType::I16: return load_le<std::int16_t>(p);
    case ScalarType::U32: return load_le<std::uint32_t>(p);
    case ScalarType::I32: return load_le<std::int32_t>(p);
    case ScalarType::U64: return static_cast<double>(load_le<std::uint64_t>(p));
    case ScalarType::I64: return static_cast<double>(load_le<std::int64_t>(p));
    case ScalarType::F32: return load_le<float>(p);
    case ScalarType::F64: return load_le<double>(p);
  }
  return 0;
}

namespace {
template <class T>
void store_rounded(std::uint8_t* p, double v) {
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  // 64-bit maxima round up to 2^bits as doubles: the largest double below
  // keeps the cast defined. Narrower maxima are exact.
  const double top = static_cast<double>(std::numeric_limits<T>::max());
  const double hi = sizeof(T) < 8 ? top : std::nextafter(top, 0.0);
  // A whole value (what integer fields mostly get) skips the rounding call.
  const bool whole = std::fabs(v) < 0x1p52 && static_cast<double>(static_cast<std::int64_t>(v)) == v;
  double r = whole ? v : std::nearbyint(v);
  if (!(r >= lo)) r = lo;
  if (r > hi) r = hi;
  store_le<T>(p, static_cast<T>(r));
}
}  // namespace

void store_scalar(ScalarType type, std::uint8_t* p, double value) {
  switch (type) {
    case ScalarType::U8: store_rounded<std::uint8_t>(p, value); break;
    case ScalarType::I8: store_rounded<std::int8_t>(p, value); break;
    case ScalarType::U16: store_rounded<std::uint16_t>(p, value); break;
    case ScalarType::I16: store_rounded<std::int16_t>(p, value); break;
    case ScalarType::U32: store_rounded<std::uint32_t>(p, value); break;
    case ScalarType::I32: store_rounded<std::int32_t>(p, value); break;
    case ScalarType::U64: store_rounded<std::uint64_t>(p, value); break;
    case ScalarType::I64: store_rounded<std::int64_t>(p, value); break;
    case ScalarType::F32: store_le<float>(p, static_cast<float>(value)); break;
    case ScalarType::F64: store_le<double>(p, value); break;
  }
}

namespace {
// f called with a zero of the C++ type a field of `type` holds: a column's
// loop instantiated per type, the type looked at once.
template <class F>
decltype(auto) with_scalar_type(ScalarType type, F&& f) {
  switch (type) {
    case ScalarType::U8: return f(std::uint8_t{});
    case ScalarType::I8: return f(std::int8_t{});
    case ScalarType::U16: return f(std::uint16_t{});
    case ScalarType::I16: return f(std::int16_t{});
    case ScalarType::U32: return f(std::uint32_t{});
    case ScalarType::I32: return f(std::int32_t{});
    case ScalarType::U64: return f(std::uint64_t{});
    case ScalarType::I64: return f(std::int64_t{});
    case ScalarType::F32: return f(float{});
    case ScalarType::F64: break;
  }
  return f(double{});
}

// store_scalar over a whole column, the type chosen once.
template <class T>
void store_column(std::uint8_t* p, std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if constexpr (std::is_floating_point_v<T>) {
      store_le<T>(p + i * sizeof(T), static_cast<T>(values[i]));
    } else {
      store_rounded<T>(p + i * sizeof(T), values[i]);
    }
  }
}
}  // namespace

namespace {
// load_scalar over the first values.size() points of a column.
template <class T>
void load_column(const std::uint8_t* p, std::span<double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(load_le<T>(p + i * sizeof(T)));
}
}  // namespace

std::vector<double> AttributeTable::column_values(std::size_t field, std::size_t count) const {
  return column_values(field, 0, count);
}

std::vector<double> AttributeTable::column_values(std::size_t field, std::size_t first, std::size_t count) const {
  if (first > size_ || count > size_ - first)
    throw Error(ErrorCode::Internal, "attribute table: values " + std::to_string(first) + ".." +
                                         std::to_string(first + count) + " of a column of " + std::to_string(size_) +
                                         " points");
  std::vector<double> values(count);
  if (folded_[field]) {
    std::fill(values.begin(), values.end(), get(field, 0));
    return values;
  }
  const std::uint8_t* p = columns_[field].data() + first * widths_[field];
  with_scalar_type(fields_[field].type, [&](auto zero) { load_column<decltype(zero)>(p, values); });
  return values;
}

void AttributeTable::set_column(std::size_t field, std::span<const double> values) {
  if (values.size() != size_)
    throw Error(ErrorCode::Internal, "attribute table: " + std::to_string(values.size()) + " values for a column of " +
                                         std::to_string(size_) + " points");
  if (folded_[field]) unfold(field, size_);
  std::uint8_t* p = columns_[field].data();
  with_scalar_type(fields_[field].type, [&](auto zero) { store_column<decltype(zero)>(p, values); });
}

void AttributeTable::fill(std::size_t field, double value) {
  if (size_ == 0) return;
  if (folded_[field]) unfold(field, size_);
  // One value stored, then copied in runs that double: a copy per value
  // took 0.2 ms a column of 110,000 points, all a constant stream's decode.
  std::uint8_t* p = columns_[field].data();
  const std::size_t bytes = size_ * widths_[field];
  store_scalar(fields_[field].type, p, value);
  for (std::size_t done = widths_[field]; done < bytes; done *= 2) std::memcpy(p + done, p, std::min(done, bytes - done));
}

namespace {
template <class T>
double largest_of(const std::uint8_t* p, std::size_t count) {
  double largest = 0;
  for (std::size_t i = 0; i < count; ++i) largest = std::max(largest, std::fabs(static_cast<double>(load_le<T>(p + i * sizeof(T)))));
  return largest;
}
}  // namespace

double AttributeTable::largest_magnitude(std::size_t field) const {
  if (size_ == 0) return 0;
  const std::uint8_t* p = columns_[field].data();
  if (folded_[field]) return std::fabs(get(field, 0));
  return with_scalar_type(fields_[field].type, [&](auto zero) { return largest_of<decltype(zero)>(p, size_); });
}

double AttributeTable::get(std::size_t field, std::size_t point) const {
  return load_scalar(fields_[field].type, value_bytes(field, point));
}

void AttributeTable::set(std::size_t field, std::size_t point, double value) {
  if (folded_[field]) unfold(field, size_);
  store_scalar(fields_[field].type, columns_[field].data() + point * widths_[field], value);
}

std::span<const std::uint8_t> AttributeTable::column(std::size_t field) const {
  if (folded_[field])
    throw Error(ErrorCode::Internal, "attribute \"" + fields_[field].name + "\": its column is folded");
  return columns_[field];
}

std::span<std::uint8_t> AttributeTable::column(std::size_t field) {
  if (folded_[field]) unfold(field, size_);
  return columns_[field];
}

void AttributeTable::fold_repeats() {
  if (size_ != 0) throw Error(ErrorCode::Internal, "attribute table: folding a table that holds points");
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    folded_[f] = true;
    columns_[f].assign(widths_[f], 0);
  }
}

std::optional<double> AttributeTable::folded_value(std::size_t field) const {
  if (!folded_[field] || size_ == 0) return std::nullopt;
  return load_scalar(fields_[field].type, columns_[field].data());
}

const std::uint8_t* AttributeTable::value_bytes(std::size_t field, std::size_t point) const {
  return columns_[field].data() + (folded_[field] ? 0 : point * widths_[field]);
}

void AttributeTable::unfold(std::size_t field, std::size_t held) {
  folded_[field] = false;
  const std::vector<std::uint8_t> value = std::move(columns_[field]);
  columns_[field].clear();
  columns_[field].reserve(held * widths_[field]);
  for (std::size_t i = 0; i < held; ++i) columns_[field].insert(columns_[field].end(), value.begin(), value.end());
}

void AttributeTable::append_value(std::size_t field, const std::uint8_t* value, std::size_t held) {
  std::vector<std::uint8_t>& c = columns_[field];
  const std::size_t w = widths_[field];
  if (folded_[field]) {
    // The first value becomes the column's; a repeat costs nothing.
    if (held == 0) std::memcpy(c.data(), value, w);
    if (std::memcmp(c.data(), value, w) == 0) return;
    unfold(field, held);
  }
  c.insert(c.end(), value, value + w);
}

void AttributeTable::reserve(std::size_t points) {
  for (std::size_t f = 0; f < fields_.size(); ++f)
    if (!folded_[f]) columns_[f].reserve(points * widths_[f]);
}

void AttributeTable::resize(std::size_t points) {
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    std::vector<std::uint8_t>& c = columns_[f];
    if (folded_[f] && points > size_) {
      // New values are zeros: a column with no value yet or holding zeros
      // stays folded; one holding another value cannot.
      if (size_ == 0) std::fill(c.begin(), c.end(), std::uint8_t{0});
      if (std::all_of(c.begin(), c.end(), [](std::uint8_t b) { return b == 0; })) continue;
      unfold(f, size_);
    }
    if (!folded_[f]) c.resize(points * widths_[f]);
  }
  size_ = points;
}

void AttributeTable::append(const AttributeTable& from, std::size_t i) {
  for (std::size_t f = 0; f < fields_.size(); ++f) append_value(f, from.value_bytes(f, i), size_);
  ++size_;
}

void AttributeTable::append_all(const AttributeTable& from) {
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    if (folded_[f] || from.folded_[f]) {
      for (std::size_t i = 0; i < from.size_; ++i) append_value(f, from.value_bytes(f, i), size_ + i);
    } else {
      columns_[f].insert(columns_[f].end(), from.columns_[f].begin(), from.columns_[f].end());
    }
  }
  size_ += from.size_;
}

namespace {

// column[k] becomes what column[order[k]] was, through `scratch`. Width by
// width so that each value is one load and one store.
template <std::size_t W>
void gather_values(std::vector<std::uint8_t>& column, std::span<const std::uint32_t> order,
                   std::vector<std::uint8_t>& scratch) {
  scratch.resize(column.size());
  const std::uint8_t* from = column.data();
  std::uint8_t* to = scratch.data();
  for (std::size_t k = 0; k < order.size(); ++k) std::memcpy(to + W * k, from + W * std::size_t{order[k]}, W);
  std::memcpy(column.data(), scratch.data(), column.size());
}

}  // namespace

void AttributeTable::reorder(std::span<const std::uint32_t> order) {
  if (order.size() != size_) throw Error(ErrorCode::Internal, "attribute table: reordering with a wrong count");
  // Each column is gathered through one scratch column rather than walked
  // cycle by cycle where it lies (order_in_place): a cycle's steps are a
  // chain of cache misses, one column after another, while a gather's reads
  // do not wait on each other. The scratch is at most one column, a small
  // part of the tile's coordinates.
  std::vector<bool> seen(size_, false);
  for (const std::uint32_t from : order) {
    if (from >= size_ || seen[from])
      throw Error(ErrorCode::Internal, "attribute table: reordering by an order that is not a permutation");
    seen[from] = true;
  }
  std::vector<std::uint8_t> scratch;
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    if (folded_[f]) continue;
    switch (widths_[f]) {
      case 1: gather_values<1>(columns_[f], order, scratch); break;
      case 2: gather_values<2>(columns_[f], order, scratch); break;
      case 4: gather_values<4>(columns_[f], order, scratch); break;
      case 8: gather_values<8>(columns_[f], order, scratch); break;
      default: order_in_place(std::span<std::uint8_t>(columns_[f]), widths_[f], order); break;
    }
  }
}

bool AttributeTable::values_before(std::size_t a, std::size_t b) const {
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    if (folded_[f]) continue;
    const int c = std::memcmp(value_bytes(f, a), value_bytes(f, b), widths_[f]);
    if (c != 0) return c < 0;
  }
  return false;
}

void AttributeTable::write_row(std::size_t point, std::uint8_t* out) const {
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    std::memcpy(out, value_bytes(f, point), widths_[f]);
    out += widths_[f];
  }
}

void AttributeTable::append_row(const std::uint8_t* in) {
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    append_value(f, in, size_);
    in += widths_[f];
  }
  ++size_;
}

}  // namespace sspc::io
