#pragma once
// Scratch paths for tests that write files. ctest runs test cases as concurrent processes
// (-j2 in CI); a fixed name under /tmp lets one case remove or overwrite another's files, so
// every path here is unique to the running test case and process.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace filtersynth::testing {

/// A directory, created if missing, that belongs to the running test case of this process:
/// <gtest TempDir>/filtersynth_<Suite>_<Test>_<pid>. Parameterised names ('/') become '_'.
/// Precondition: called from inside a test body.
inline std::string scratch_dir() {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("filtersynth_") + t->test_suite_name() + "_" + t->name() + "_" +
                     std::to_string(::getpid());
  for (char& c : name)
    if (c == '/') c = '_';
  const std::filesystem::path d = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::create_directories(d);
  return d.string();
}

/// The path of `file` in scratch_dir().
inline std::string scratch_path(const std::string& file) {
  return (std::filesystem::path(scratch_dir()) / file).string();
}

}  // namespace filtersynth::testing
