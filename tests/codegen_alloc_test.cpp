// Zero heap allocations in the generated filters' step(), counted by replacing the global
// allocation functions (codegen/allocation_counter.cpp). The runtime filter, which allocates
// Eigen temporaries, shows that the counter sees allocations at all.
#include "allocation_counter.hpp"
#include "strict_harness.hpp"

#include "filtersynth/io/result_json.hpp"

#include "filtersynth/filters/adft_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using codegen_harness::Harness;

TEST(GeneratedFilters, StepAllocatesNothing) {
  std::printf("malloc counted: %s\n", alloc_probe::counts_malloc()
                                          ? "yes"
                                          : "no (AddressSanitizer build: operator new only)");
  for (Harness (*make)() : {codegen_harness::ins_double, codegen_harness::ins_float,
                            codegen_harness::random1_double, codegen_harness::random1_float,
                            codegen_harness::random2_double, codegen_harness::random2_float,
                            codegen_harness::random3_double, codegen_harness::random3_float}) {
    const Harness h = make();
    const size_t steps = 1000;
    std::vector<double> y(steps * h.sizes.outputs), dt(steps), out(steps * h.sizes.states);
    for (size_t k = 0; k < y.size(); ++k) y[k] = 1e-3 * std::sin(0.01 * double(k));
    for (size_t k = 0; k < steps; ++k)
      dt[k] = k % 100 == 50 ? 0.02 : h.sizes.nominal_dt;  // includes recomputations
    alloc_probe::start();
    h.run(nullptr, y.data(), dt.data(), steps, out.data());
    const long n = alloc_probe::stop();
    EXPECT_EQ(n, 0) << h.name;
    for (double v : out) ASSERT_TRUE(std::isfinite(v)) << h.name;
  }
}

TEST(AllocationCounter, SeesOperatorNew) {
  alloc_probe::start();
  std::vector<double> v(100, 1.0);
  const long n = alloc_probe::stop();
  EXPECT_GE(n, 1);
  EXPECT_EQ(v.size(), 100u);
}

// Eigen allocates with malloc, which only the build without AddressSanitizer can count.
TEST(AllocationCounter, SeesTheRuntimeFiltersAllocations) {
  if (!alloc_probe::counts_malloc())
    GTEST_SKIP() << "malloc belongs to AddressSanitizer in this build";
  const auto fd = filtersynth::io::filter_data_from_result(
      filtersynth::io::read_json_file(std::string(FS_GENERATED_DIR) + "/ins_result.json"));
  filtersynth::filters::AdftFilter f(fd.plant, fd.Lbar, fd.g, fd.h);
  const Eigen::Vector3d y(1e-3, -1e-3, 1e-5);
  f.step(y, 0.01);
  alloc_probe::start();
  for (int k = 0; k < 10; ++k) f.step(y, 0.01);
  EXPECT_GT(alloc_probe::stop(), 0);
}

}  // namespace
