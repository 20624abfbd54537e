#pragma once
// The message of the exception a call throws, for tests that check what an error says.

#include <exception>
#include <functional>
#include <string>

namespace filtersynth::testing {

/// The what() of the exception of type E that f throws, or `none` when f returns normally. An
/// exception of another type propagates, so that the test fails on it instead of reading a
/// message it did not expect.
template <class E = std::exception>
std::string error_message(const std::function<void()>& f, const std::string& none = "") {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return none;
}

}  // namespace filtersynth::testing
