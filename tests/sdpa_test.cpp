// SDPA sparse format: round trip through the writer and reader, SDPA's own example 1 (optimum
// 41.9 for the maximisation form, i.e. c'x = -41.9, as printed in the SDPA manual and by CSDP),
// and malformed files.
#include "filtersynth/lmi/sdpa.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/testing/matrix_compare.hpp"
#include "filtersynth/testing/sdp_examples.hpp"

#include <gmock/gmock.h>

#include <sstream>

namespace filtersynth::synthesis {
namespace {

using filtersynth::testing::MatricesNear;
using ::testing::HasSubstr;

const char* kExample1 = R"("Example 1: mDim = 3, nBLOCK = 1, {2}"
   3  =  mDIM
   1  =  nBLOCK
   2  = bLOCKsTRUCT
{48, -8, 20}
0 1 1 1 -11
0 1 2 2 23
1 1 1 1 10
1 1 1 2 4
2 1 2 2 -8
3 1 1 2 -8
3 1 2 2 -2
)";

TEST(Sdpa, ReadsSdpaExample1AndSolvesIt) {
  std::istringstream in(kExample1);
  const SdpProblem p = read_sdpa(in, "example1");
  ASSERT_EQ(p.num_variables(), 3);
  ASSERT_EQ(p.blocks.size(), 1u);
  // F_0 = G_0, F_1 = -G_1.
  Matrix G0(2, 2), G1(2, 2);
  G0 << -11, 0, 0, 23;
  G1 << 10, 4, 4, 0;
  EXPECT_TRUE(MatricesNear(p.blocks[0].coefficient(3), G0, 0));
  EXPECT_TRUE(MatricesNear(p.blocks[0].coefficient(0), -G1, 0));
  const SdpResult r = IpoptLogDetSolver().solve(p);
  ASSERT_EQ(r.status, SolutionStatus::kSolved) << r.message;
  EXPECT_NEAR(r.objective, -41.9, 41.9e-8);
}

TEST(Sdpa, RoundTripIsExact) {
  for (auto& ex : filtersynth::testing::all_examples()) {
    const SdpProblem p = ex.program->canonicalize();
    std::stringstream s;
    write_sdpa(p, s);
    const SdpProblem q = read_sdpa(s, ex.name);
    ASSERT_EQ(q.num_variables(), p.num_variables()) << ex.name;
    ASSERT_EQ(q.blocks.size(), p.blocks.size());
    EXPECT_TRUE(MatricesNear(q.c, p.c, 0)) << ex.name;
    for (size_t b = 0; b < p.blocks.size(); ++b) {
      for (int i = 0; i <= p.num_variables(); ++i) {
        EXPECT_TRUE(MatricesNear(q.blocks[b].coefficient(i), p.blocks[b].coefficient(i), 0))
            << ex.name;
      }
    }
  }
}

TEST(Sdpa, DiagonalBlocks) {
  // min x1 + x2 s.t. x1 >= 1, x2 >= 2 as an LP block: optimum 3 (closed form).
  std::istringstream in("2\n1\n-2\n1 1\n0 1 1 1 1\n0 1 2 2 2\n1 1 1 1 1\n2 1 2 2 1\n");
  const SdpProblem p = read_sdpa(in);
  EXPECT_TRUE(p.blocks[0].diagonal);
  const SdpResult r = IpoptLogDetSolver().solve(p);
  ASSERT_EQ(r.status, SolutionStatus::kSolved) << r.message;
  EXPECT_NEAR(r.objective, 3.0, 3e-8);
}

void expect_parse_error(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  try {
    (void)read_sdpa(in, "bad.dat-s");
    ADD_FAILURE() << "no exception for: " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.dat-s:"));
    EXPECT_THAT(e.what(), HasSubstr(what));
  }
}

TEST(Sdpa, MalformedFilesGetClearErrors) {
  expect_parse_error("", "an empty file found");
  expect_parse_error("\r\r\r", "only blanks and line breaks found");
  expect_parse_error("x\n", "number of variables (mDIM): an integer expected, 'x' found");
  expect_parse_error("1\n1\n2\n1\n0 1 3 3 1\n", "an integer in 1..2 expected, '3' found");
  expect_parse_error("1\n1\n2\n1\n0 2 1 1 1\n", "block number: an integer in 1..1 expected");
  expect_parse_error("1\n1\n2\n1\n5 1 1 1 1\n", "matrix number: an integer in 0..1 expected");
  expect_parse_error("1\n1\n-2\n1\n1 1 1 2 1\n", "a diagonal entry expected, (1,2) found");
  expect_parse_error("1\n1\n2\n1\n1 1 1 1 1\n1 1 1 1 2\n", "given twice");
  expect_parse_error("1\n1\n2\n1\n1 1 1 1 nan\n", "a decimal number expected, 'nan' found");
  expect_parse_error("1\n1\n2\n1\n1 1 1 1 0x10\n", "a decimal number expected, '0x10' found");
  expect_parse_error(std::string("1\n1\n2\n1\n1 1 1 1 1\0"
                                 "5\n",
                                 20),
                     "control character");
  expect_parse_error("1\n1\n2\n1\n1 1 1 1\n", "entry value expected, the end of the file found");
  expect_parse_error("2\n1\n2\n1\n", "c_2 expected");
  expect_parse_error("2\n1\n2\n0 0\n0 1 1 1 1\n1 1 1 1 1\n", "variable x2 has no nonzero entry");
  expect_parse_error("0\n1\n2\n", "at least 1 expected, 0 found");
  EXPECT_THROW(read_sdpa_file("/nonexistent/file.dat-s"), std::invalid_argument);
}

// Declared sizes are checked against the limits before anything is allocated, and the message
// names the limit and how to raise it; a raised limit lets the same file through.
TEST(Sdpa, LimitsAreCheckedBeforeAllocating) {
  expect_parse_error("1\n1\n20000\n1\n1 1 1 1 1\n",
                     "above the limit max_block_size = 4096 (raise it with --limit "
                     "max_block_size=N)");
  expect_parse_error("100000000\n1\n1\n", "max_variables");
  expect_parse_error("1\n1000000\n", "max_blocks");
  InputLimits small;
  small.set("max_entries=1");
  std::istringstream in("1\n1\n2\n1\n1 1 1 1 1\n1 1 2 2 1\n");
  EXPECT_THROW((void)read_sdpa(in, "x", small), std::invalid_argument);
  InputLimits big;
  big.set("max_block_size=5000");
  std::istringstream ok("1\n1\n4097\n1\n1 1 1 1 1\n");
  EXPECT_EQ(read_sdpa(ok, "x", big).blocks[0].size, 4097);
  EXPECT_THROW(big.set("no_such_limit=3"), std::invalid_argument);
  EXPECT_THROW(big.set("max_blocks=0"), std::invalid_argument);
}

}  // namespace
}  // namespace filtersynth::synthesis
