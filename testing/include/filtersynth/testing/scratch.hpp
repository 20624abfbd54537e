#pragma once
// Scratch paths for tests that write files. ctest runs test cases as concurrent processes
// (-j2 in CI); a fixed name under /tmp lets one case remove or overwrite another's files, so
// every path here is unique to the running test case and process.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace filtersynth::testing {

/// <gtest TempDir>/filtersynth_<Suite>_<Test>_<pid> for test case t of this process.
/// Parameterised names ('/') become '_'.
inline std::filesystem::path scratch_dir_of(const ::testing::TestInfo& t) {
  std::string name = std::string("filtersynth_") + t.test_suite_name() + "_" + t.name() + "_" +
                     std::to_string(::getpid());
  for (char& c : name)
    if (c == '/') c = '_';
  return std::filesystem::path(::testing::TempDir()) / name;
}

/// A directory, created if missing, that belongs to the running test case of this process
/// (scratch_dir_of). It is removed when the test case passes (or is skipped) and kept for a look
/// when it fails.
/// Precondition: called from inside a test body.
inline std::string scratch_dir() {
  const std::filesystem::path d =
      scratch_dir_of(*::testing::UnitTest::GetInstance()->current_test_info());
  std::filesystem::create_directories(d);
  return d.string();
}

/// Removes a passed test case's scratch directory (registered once per test program below).
class ScratchCleaner : public ::testing::EmptyTestEventListener {
  void OnTestEnd(const ::testing::TestInfo& t) override {
    if (t.result()->Failed()) return;  // passed or skipped: nothing to look at
    std::error_code ec;                // nothing to remove, or not removable: leave it
    std::filesystem::remove_all(scratch_dir_of(t), ec);
  }
};
inline const bool kScratchCleanerRegistered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new ScratchCleaner);
  return true;
}();

/// The path of `file` in scratch_dir().
inline std::string scratch_path(const std::string& file) {
  return (std::filesystem::path(scratch_dir()) / file).string();
}

}  // namespace filtersynth::testing
