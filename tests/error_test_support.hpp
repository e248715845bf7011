#pragma once
// Shared by every test that checks a refusal: sspc::ErrorCode printed by
// its name in Catch's messages, the code a call throws, and an assertion
// that a call throws sspc::Error with a given code and a message naming
// what failed.
#include <catch2/catch.hpp>
#include <string>
#include <string_view>

#include "error/error.hpp"

namespace Catch {
template <>
struct StringMaker<sspc::ErrorCode> {
  static std::string convert(sspc::ErrorCode code) { return sspc::error_code_name(code); }
};
}  // namespace Catch

namespace sspc::test {

// Runs action; returns the code of the sspc::Error it throws (its message
// kept for the report of a later failure). When it throws nothing the test
// fails; other exceptions propagate and fail it too.
inline ErrorCode code_of(auto&& action) {
  try {
    action();
  } catch (const Error& e) {
    UNSCOPED_INFO("message: " << e.what());
    return e.code();
  }
  FAIL("no sspc::Error was thrown");
  return ErrorCode::Internal;
}

// Runs f and requires that it throws sspc::Error with `code` and a message
// containing `fragment`.
template <class F>
void require_error(F&& f, ErrorCode code, std::string_view fragment = {}) {
  try {
    f();
  } catch (const Error& e) {
    INFO("message: " << e.what());
    CHECK(e.code() == code);
    if (!fragment.empty()) {
      CHECK(std::string_view(e.what()).find(fragment) != std::string_view::npos);
    }
    return;
  }
  FAIL("no sspc::Error was thrown");
}

}  // namespace sspc::test
