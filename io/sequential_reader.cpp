#include "io/sequential_reader.hpp"

#include <algorithm>
#include <cstring>

#include "error/error.hpp"

namespace sspc::io {

SequentialReader::SequentialReader(std::shared_ptr<const ByteSource> source,
                                   std::size_t buffer_size)
    : source_(std::move(source)),
      // A small file needs no more buffer than its own size.
      buffer_(static_cast<std::size_t>(std::clamp<std::uint64_t>(
          source_->size(), 64, std::max<std::size_t>(buffer_size, 64)))) {}

bool SequentialReader::refill() {
  begin_ = 0;
  end_ = source_->read_at(position_, buffer_);
  return end_ > 0;
}

std::size_t SequentialReader::read(std::span<std::uint8_t> out) {
  if (out.empty()) return 0;  // memcpy must not see a null span
  std::size_t done = std::min(out.size(), buffered());
  std::memcpy(out.data(), buffer_.data() + begin_, done);
  begin_ += done;
  position_ += done;
  if (done == out.size()) return done;
  // Large requests bypass the buffer: the bulk vertex path reads megabytes.
  if (out.size() - done >= buffer_.size()) {
    const std::size_t got = source_->read_at(position_, out.subspan(done));
    position_ += got;
    return done + got;
  }
  if (!refill()) return done;
  const std::size_t more = std::min(out.size() - done, buffered());
  std::memcpy(out.data() + done, buffer_.data() + begin_, more);
  begin_ += more;
  position_ += more;
  return done + more;
}

void SequentialReader::seek(std::uint64_t position) {
  position_ = std::min(position, source_->size());
  begin_ = end_ = 0;
}

std::uint64_t SequentialReader::skip(std::uint64_t n) {
  if (n <= buffered()) {
    begin_ += static_cast<std::size_t>(n);
    position_ += n;
    return n;
  }
  const std::uint64_t skipped = std::min(n, remaining());
  position_ += skipped;
  begin_ = end_ = 0;
  return skipped;
}

bool SequentialReader::read_line(std::string& line, std::size_t max_length) {
  line.clear();
  bool any = false;
  for (;;) {
    if (buffered() == 0 && !refill()) break;
    any = true;
    const std::uint8_t* start = buffer_.data() + begin_;
    const void* newline = std::memchr(start, '\n', buffered());
    const std::size_t take =
        newline ? static_cast<std::size_t>(
                      static_cast<const std::uint8_t*>(newline) - start)
                : buffered();
    if (line.size() + take > max_length) {
      throw Error(ErrorCode::Corrupted,
                  name() + ": line " + std::to_string(line_number_) +
                      " is longer than " + std::to_string(max_length) +
                      " bytes");
    }
    line.append(reinterpret_cast<const char*>(start), take);
    begin_ += take;
    position_ += take;
    if (newline) {
      ++begin_;
      ++position_;
      break;
    }
  }
  if (!any) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  ++line_number_;
  return true;
}

}  // namespace sspc::io
