#include "io/pcd_writer.hpp"

#include <optional>

#include "io/point_encoding.hpp"

namespace sspc::io {
namespace {

// The columns of `fields`, red green blue (and alpha) packed at red's place
// when they are all uint8.
std::vector<AttributeColumn> pcd_columns(const std::vector<AttributeField>& fields) {
  const auto byte_field = [&](const char* name) -> std::optional<std::size_t> {
    for (std::size_t j = 0; j < fields.size(); ++j) {
      if (fields[j].name == name && fields[j].type == ScalarType::U8) return j;
    }
    return std::nullopt;
  };
  const auto r = byte_field("red"), g = byte_field("green"), b = byte_field("blue"),
             a = byte_field("alpha");
  std::vector<AttributeColumn> columns;
  for (const AttributeColumn& c : plain_columns(fields)) {
    if (!(r && g && b)) {
      columns.push_back(c);
    } else if (c.field == *r) {
      AttributeColumn packed = c;
      packed.packed = a ? 4 : 3;
      packed.type = a ? ScalarType::U32 : ScalarType::F32;
      packed.packed_fields = {*r, *g, *b, a.value_or(0)};
      columns.push_back(packed);
    } else if (c.field != *g && c.field != *b && !(a && c.field == *a)) {
      columns.push_back(c);
    }
  }
  return columns;
}

char pcd_type_letter(ScalarType type) {
  if (type == ScalarType::F32 || type == ScalarType::F64) return 'F';
  const bool is_signed = type == ScalarType::I8 || type == ScalarType::I16 ||
                         type == ScalarType::I32 || type == ScalarType::I64;
  return is_signed ? 'I' : 'U';
}

}  // namespace

PcdWriter::PcdWriter(std::string path, PcdWriterOptions options)
    : file_(std::move(path), options.point_count ? WriteOrder::sequential : WriteOrder::rewrites),
      options_(std::move(options)), point_count_(options_.point_count) {
  check_header_names(options_.attributes, file_.target());
  layout_ = {options_.write_normals, options_.double_precision, pcd_columns(options_.attributes)};
  write_header();
}

PcdWriter::~PcdWriter() = default;

void PcdWriter::write_header() {
  const int fields = options_.write_normals ? 6 : 3;
  const auto repeat = [&](const char* word) {
    std::string line;
    for (int i = 0; i < fields; ++i) line += std::string(" ") + word;
    return line;
  };
  const std::string count = point_count_.known() ? std::to_string(point_count_.value())
                                                 : padded_count(0);
  std::string header = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z";
  if (options_.write_normals) header += " normal_x normal_y normal_z";
  std::string sizes = repeat(options_.double_precision ? "8" : "4");
  std::string types = repeat("F"), counts = repeat("1");
  for (const AttributeColumn& c : layout_.attributes) {
    header += " ";
    header += c.packed == 3 ? "rgb" : c.packed == 4 ? "rgba" : options_.attributes[c.field].name;
    sizes += ' ';
    sizes += std::to_string(scalar_size(c.type));
    types += std::string(" ") + pcd_type_letter(c.type);
    counts += " 1";
  }
  header += "\nSIZE" + sizes + "\nTYPE" + types + "\nCOUNT" + counts + "\nWIDTH ";
  width_offset_ = header.size();
  header += count + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS ";
  points_offset_ = header.size();
  header += count + "\nDATA " + (options_.ascii ? "ascii" : "binary") + "\n";
  file_.write(header.data(), header.size());
}

void PcdWriter::write(const PointBlock& block) {
  check_block(block, options_.write_normals, path(), &options_.attributes);
  point_count_.check_room(written_, block.size(), path());
  buffer_.clear();
  if (options_.ascii) {
    append_text_records(buffer_, block, layout_, ' ');
  } else {
    append_binary_records(buffer_, block, layout_, false);
  }
  file_.write(buffer_.data(), buffer_.size());
  written_ += block.size();
}

void PcdWriter::commit() {
  if (file_.committed()) return;
  point_count_.check_complete(written_, path());
  if (!point_count_.known()) {
    const std::string digits = padded_count(written_);
    file_.overwrite(width_offset_, digits.data(), digits.size());
    file_.overwrite(points_offset_, digits.data(), digits.size());
  }
  file_.commit();
}

}  // namespace sspc::io
