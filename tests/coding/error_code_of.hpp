#pragma once
// The ErrorCode of the sspc::Error that `action` throws; fails the test
// when it throws none.
#include <catch2/catch.hpp>

#include "error/error.hpp"

namespace sspc::test {

inline ErrorCode code_of(auto&& action) {
  try {
    action();
  } catch (const Error& e) {
    return e.code();
  }
  FAIL("no sspc::Error thrown");
  return ErrorCode::Internal;
}

}  // namespace sspc::test
