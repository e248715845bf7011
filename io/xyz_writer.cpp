#include "io/xyz_writer.hpp"

#include "io/point_encoding.hpp"

namespace sspc::io {

XyzWriter::XyzWriter(std::string path, XyzWriterOptions options)
    : file_(std::move(path)), options_(std::move(options)), point_count_(options_.point_count) {
  check_header_names(options_.attributes, file_.target());
  layout_ = {options_.write_normals, options_.double_precision, plain_columns(options_.attributes),
             options_.coordinate_decimals};
  if (!options_.csv && options_.attributes.empty()) return;
  const char separator = options_.csv ? ',' : ' ';
  std::string header;
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz"}) {
    if (name[0] == 'n' && !options_.write_normals) break;
    header += name;
    header += separator;
  }
  for (const AttributeField& f : options_.attributes) header += f.name + separator;
  header.back() = '\n';
  file_.write(header.data(), header.size());
}

XyzWriter::~XyzWriter() = default;

void XyzWriter::write(const PointBlock& block) {
  check_block(block, options_.write_normals, path(), &options_.attributes);
  point_count_.check_room(written_, block.size(), path());
  buffer_.clear();
  append_text_records(buffer_, block, layout_, options_.csv ? ',' : ' ');
  file_.write(buffer_.data(), buffer_.size());
  written_ += block.size();
}

void XyzWriter::commit() {
  if (file_.committed()) return;
  point_count_.check_complete(written_, path());
  file_.commit();
}

}  // namespace sspc::io
