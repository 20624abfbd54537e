#pragma once
// What every fuzz target asserts about a rejected input: one line, of bounded length (the
// project's message form, issue 13). A violation aborts, which libFuzzer reports as a finding.

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace filtersynth::fuzz {

/// Aborts unless e's message is a single line of at most 600 characters.
inline void check_message(const std::invalid_argument& e) {
  const std::string m = e.what();
  if (m.find('\n') != std::string::npos || m.size() > 600) std::abort();
}

}  // namespace filtersynth::fuzz
