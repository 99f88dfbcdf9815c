#pragma once
// The message of an expected exception, and what it must say, for tests of what a reader refuses.

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace monovbi::testing {

/// What `f` throws as an E, or "" if it throws nothing.
template <class E, class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

/// Expects `message` to be one line holding every fragment: an error a user can read at once.
inline void expect_one_line_with(const std::string& message, const std::vector<std::string>& fragments) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  for (const auto& f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message << "\n  lacks: " << f;
}

}  // namespace monovbi::testing
