// The sweep's ChildPool gives each concurrent child one BLAS/OpenMP thread (a sweep's jobs already
// fill the cores; docs/sweeps.md), keeps a caller's own choice, and leaves a single job alone.
// The child is /usr/bin/env, so what is checked is the environment the child actually received.
#include "filtersynth/testing/scratch.hpp"
#include "sweep_point_runner.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace filtersynth::cli {
namespace {

std::string child_environment(int jobs) {
  ChildPool pool("/usr/bin/env", jobs);
  PointTask task;
  task.json_path = testing::scratch_path("env" + std::to_string(jobs) + ".json");
  pool.start(task);
  const nlohmann::json row = pool.wait_one();
  EXPECT_EQ(row.value("exit_code", -1), 0) << row.dump();
  std::ifstream in(task.json_path + ".log");
  std::stringstream text;
  text << in.rdbuf();
  return "\n" + text.str();
}

void clear_thread_settings() {
  unsetenv("OPENBLAS_NUM_THREADS");
  unsetenv("OMP_NUM_THREADS");
}

TEST(ChildPool, ConcurrentChildrenRunOneBlasAndOpenMpThread) {
  clear_thread_settings();
  const std::string env = child_environment(2);
  EXPECT_NE(env.find("\nOPENBLAS_NUM_THREADS=1\n"), std::string::npos) << env;
  EXPECT_NE(env.find("\nOMP_NUM_THREADS=1\n"), std::string::npos) << env;
  EXPECT_NE(env.find("\nPATH="), std::string::npos) << "the rest of the environment is passed on";
}

TEST(ChildPool, OneJobAndTheCallersOwnSettingAreLeftAlone) {
  clear_thread_settings();
  const std::string one = child_environment(1);
  EXPECT_EQ(one.find("\nOPENBLAS_NUM_THREADS="), std::string::npos) << one;
  EXPECT_EQ(one.find("\nOMP_NUM_THREADS="), std::string::npos) << one;
  setenv("OMP_NUM_THREADS", "3", 1);
  const std::string env = child_environment(2);
  EXPECT_NE(env.find("\nOMP_NUM_THREADS=3\n"), std::string::npos) << env;
  EXPECT_EQ(env.find("\nOMP_NUM_THREADS=1\n"), std::string::npos) << env;
  clear_thread_settings();
}

}  // namespace
}  // namespace filtersynth::cli
