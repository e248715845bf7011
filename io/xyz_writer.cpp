#include "io/xyz_writer.hpp"

#include "io/point_encoding.hpp"

namespace sspc::io {

XyzWriter::XyzWriter(std::string path, XyzWriterOptions options)
    : file_(std::move(path)), options_(options), point_count_(options.point_count) {
  if (!options_.csv) return;
  const std::string header = options_.write_normals ? "x,y,z,nx,ny,nz\n" : "x,y,z\n";
  file_.write(header.data(), header.size());
}

XyzWriter::~XyzWriter() = default;

void XyzWriter::write(const PointBlock& block) {
  check_block(block, options_.write_normals, path());
  point_count_.check_room(written_, block.size(), path());
  buffer_.clear();
  append_text_records(buffer_, block, {options_.write_normals, options_.double_precision},
                      options_.csv ? ',' : ' ');
  file_.write(buffer_.data(), buffer_.size());
  written_ += block.size();
}

void XyzWriter::commit() {
  if (file_.committed()) return;
  point_count_.check_complete(written_, path());
  file_.commit();
}

}  // namespace sspc::io
