#pragma once
// Running gnuplot so that no half-written picture is ever left behind.

#include <string>

namespace filtersynth::cli {

/// Feeds `script` to gnuplot; the script must write its picture to `tmp`, which is renamed to
/// `png` on success and removed on failure. `png` must be a new name or a regular file
/// (check_output_path) and `tmp` must not exist: gnuplot would write through a symlink there.
/// Paths inside the script must be quoted by the caller. @throws std::invalid_argument for a
/// refused path, std::runtime_error naming `png` when gnuplot fails.
void plot_with_gnuplot(const std::string& script, const std::string& tmp, const std::string& png);

}  // namespace filtersynth::cli
