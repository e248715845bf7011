#pragma once
// Buffered forward reading over a ByteSource: byte runs, skips and text
// lines, with the byte offset and line number kept for error messages.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/byte_source.hpp"

namespace sspc::io {

class SequentialReader {
 public:
  explicit SequentialReader(std::shared_ptr<const ByteSource> source,
                            std::size_t buffer_size = kDefaultBufferSize);

  static constexpr std::size_t kDefaultBufferSize = std::size_t{1} << 20;

  const std::string& name() const { return source_->name(); }
  std::uint64_t position() const { return position_; }
  std::uint64_t remaining() const { return source_->size() - position_; }
  // 1-based number of the line that the next read_line() returns.
  std::uint64_t line_number() const { return line_number_; }

  // Copies up to out.size() bytes; fewer only at the end of the source.
  std::size_t read(std::span<std::uint8_t> out);
  // Moves to byte `position` (at most the source's size); the line number
  // no longer counts from the start after it.
  void seek(std::uint64_t position);
  // Skips up to n bytes; returns how many were skipped.
  std::uint64_t skip(std::uint64_t n);
  // Reads the next line without its "\n" or "\r\n"; false at the end of the
  // source. A line longer than max_length throws Corrupted.
  bool read_line(std::string& line, std::size_t max_length);

 private:
  std::size_t buffered() const { return end_ - begin_; }
  bool refill();

  std::shared_ptr<const ByteSource> source_;
  std::vector<std::uint8_t> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  std::uint64_t position_ = 0;       // offset of buffer_[begin_] in the source
  std::uint64_t line_number_ = 1;
};

}  // namespace sspc::io
