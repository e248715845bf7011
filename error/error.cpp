#include "error/error.hpp"

namespace sspc {

const char* error_code_name(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid argument";
    case ErrorCode::Io: return "i/o error";
    case ErrorCode::Truncated: return "truncated input";
    case ErrorCode::Corrupted: return "corrupted input";
    case ErrorCode::ChecksumMismatch: return "checksum mismatch";
    case ErrorCode::VersionUnsupported: return "unsupported version";
    case ErrorCode::LimitExceeded: return "limit exceeded";
    case ErrorCode::Internal: return "internal error";
  }
  return "unknown error";
}

}  // namespace sspc
