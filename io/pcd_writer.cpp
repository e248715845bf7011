#include "io/pcd_writer.hpp"

#include "io/point_encoding.hpp"

namespace sspc::io {

PcdWriter::PcdWriter(std::string path, PcdWriterOptions options)
    : file_(std::move(path)), options_(options), point_count_(options.point_count) {
  write_header();
}

PcdWriter::~PcdWriter() = default;

void PcdWriter::write_header() {
  const int fields = options_.write_normals ? 6 : 3;
  const auto repeat = [&](const char* word) {
    std::string line;
    for (int i = 0; i < fields; ++i) line += std::string(" ") + word;
    return line + "\n";
  };
  const std::string count = point_count_.known() ? std::to_string(point_count_.value())
                                                 : padded_count(0);
  std::string header = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z";
  if (options_.write_normals) header += " normal_x normal_y normal_z";
  header += "\nSIZE" + repeat(options_.double_precision ? "8" : "4");
  header += "TYPE" + repeat("F") + "COUNT" + repeat("1") + "WIDTH ";
  width_offset_ = header.size();
  header += count + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS ";
  points_offset_ = header.size();
  header += count + "\nDATA " + (options_.ascii ? "ascii" : "binary") + "\n";
  file_.write(header.data(), header.size());
}

void PcdWriter::write(const PointBlock& block) {
  check_block(block, options_.write_normals, path());
  point_count_.check_room(written_, block.size(), path());
  buffer_.clear();
  const RecordLayout layout{options_.write_normals, options_.double_precision};
  if (options_.ascii) {
    append_text_records(buffer_, block, layout, ' ');
  } else {
    append_binary_records(buffer_, block, layout, false);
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
