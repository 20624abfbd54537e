#pragma once
// Writing output files so that nothing is ever half-written: write a temporary file beside the
// target, then rename it into place.

#include <string>

namespace filtersynth::cli {

/// Writes `contents` to `path` atomically. @throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace filtersynth::cli
