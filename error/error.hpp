#pragma once
// The single exception type of sspc. Every layer throws it; the CLI maps
// its code to an exit status. Codes are pinned: tests assert the exact code.
#include <stdexcept>
#include <string>

namespace sspc {

enum class ErrorCode : int {
  InvalidArgument = 1,  // a parameter or option the user gave is unusable
  Io = 2,               // the operating system refused a read, write or rename
  Truncated = 3,        // input ends before a declared length
  Corrupted = 4,        // input bytes contradict the format
  ChecksumMismatch = 5, // a stored checksum disagrees with the bytes
  VersionUnsupported = 6,
  LimitExceeded = 7,    // a declared count or size is over a documented limit
  Internal = 8,         // a broken invariant inside sspc itself
};

const char* error_code_name(ErrorCode code) noexcept;

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace sspc
