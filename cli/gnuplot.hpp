#pragma once
// Running gnuplot so that no half-written picture is ever left behind.

#include <string>

namespace filtersynth::cli {

/// Feeds `script` to gnuplot; the script must write its picture to `tmp`, which is renamed to
/// `png` on success and removed on failure. @throws std::runtime_error naming `png`.
void plot_with_gnuplot(const std::string& script, const std::string& tmp, const std::string& png);

}  // namespace filtersynth::cli
