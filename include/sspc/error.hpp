#pragma once
// What the library throws. Every failure is an sspc::Error carrying a pinned
// sspc::ErrorCode (InvalidArgument, Io, Truncated, Corrupted,
// ChecksumMismatch, VersionUnsupported, LimitExceeded, Internal) and a
// message naming the file, tile and byte offset: the one type the whole
// engine throws, given here unchanged so that one catch covers all of it.
// A job stopped by its progress callback throws sspc::Cancelled instead: it
// is a request, not a failure, and leaves nothing behind either.
#include <stdexcept>

#include "error/error.hpp"

namespace sspc {

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("sspc: cancelled by the progress callback") {}
};

}  // namespace sspc
