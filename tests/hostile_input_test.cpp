// Issue 13's fixes that a bad-input corpus cannot show (tests/bad_inputs has those): what the
// atomic writer does to existing files, what the code generator does with hostile provenance,
// and the bounds of the recursive readers, called directly.
#include "atomic_file.hpp"
#include "filtersynth/codegen/codegen.hpp"
#include "filtersynth/io/problem_file.hpp"
#include "filtersynth/io/result_json.hpp"
#include "filtersynth/testing/error_message.hpp"
#include "filtersynth/testing/scratch.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <gmock/gmock.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using filtersynth::cli::check_output_path;
using filtersynth::cli::write_file_atomically;
using filtersynth::testing::error_message;
using ::testing::HasSubstr;

std::string dir() {
  return filtersynth::testing::scratch_dir();
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, ReplacesARegularFileWithTheUmaskModeAndLeavesNothingElse) {
  const std::string t = dir() + "/out.json";
  std::ofstream(t) << "old";
  ::chmod(t.c_str(), 0700);
  std::ofstream(t + ".tmp") << "the user's own file";  // a fixed staging name would consume it
  const mode_t old = ::umask(022);
  write_file_atomically(t, "new");
  ::umask(old);
  EXPECT_EQ(slurp(t), "new");
  struct stat st {};
  ASSERT_EQ(::stat(t.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u) << "the mode follows the umask, not the old file";
  EXPECT_EQ(slurp(t + ".tmp"), "the user's own file");
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir())) files += e.path().filename() != "" ? 1 : 0;
  EXPECT_EQ(files, 2u) << "no temporary file left behind";
  fs::remove_all(dir());
}

TEST(AtomicFile, RefusesLinksFifosDirectoriesDevicesAndInputs) {
  const std::string d = dir();
  std::ofstream(d + "/victim") << "keep";
  fs::create_symlink(d + "/victim", d + "/link");
  ::mkfifo((d + "/fifo").c_str(), 0600);
  fs::create_directory(d + "/sub");
  std::ofstream(d + "/input.yaml") << "plant: 1";
  fs::create_hard_link(d + "/input.yaml", d + "/hard.yaml");
  for (const std::string& t : {d + "/link", d + "/fifo", d + "/sub", std::string("/dev/null")})
    EXPECT_THAT(error_message([&] { write_file_atomically(t, "x"); }), HasSubstr("found")) << t;
  EXPECT_EQ(slurp(d + "/victim"), "keep");
  EXPECT_THAT(error_message([&] { check_output_path(d + "/hard.yaml", {d + "/input.yaml"}); }),
              HasSubstr("overwrite the input"));
  EXPECT_THAT(
      error_message([&] { check_output_path(d + "/sub/../input.yaml", {d + "/input.yaml"}); }),
      HasSubstr("overwrite the input"));
  EXPECT_THAT(error_message([&] { check_output_path(d + "/missing/out.json"); }),
              HasSubstr("does not exist"));
  fs::remove_all(d);
}

// A provenance line (the problem's path, the status) is pasted into // comments: a newline in it
// must not start a line of code.
TEST(Codegen, ProvenanceCannotInjectCodeAndTheClassNameCannotBeAMember) {
  const std::string res = slurp(std::string(FS_SOURCE_DIR) + "/tests/bad_inputs/_good/good.json");
  const nlohmann::json j = nlohmann::json::parse(res);
  const filtersynth::io::FilterData fd = filtersynth::io::filter_data_from_result(j);
  filtersynth::filters::CodegenInput in;
  in.plant = fd.plant, in.Lbar = fd.Lbar, in.g = fd.g_text, in.h = fd.h_text;
  in.constants = fd.constants;
  in.provenance = {"Problem file: /tmp/x\n#error injected\n", "ends in a backslash \\"};
  filtersynth::filters::CodegenOptions o;
  o.class_name = "Filter", o.generator_version = "1\n#define X";
  const std::string text = filtersynth::filters::generate_filter_header(in, o);
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_NE(line.rfind("#error", 0), 0u) << line;
    EXPECT_NE(line.rfind("#define", 0), 0u) << line;
    if (line.rfind("//", 0) == 0) {
      EXPECT_NE(line.back(), '\\') << line;
    }
  }
  for (const char* member : {"step", "reset", "state", "kStates", "kLbar", "power", "residual"}) {
    o.class_name = member;
    EXPECT_THAT(error_message([&] { filtersynth::filters::generate_filter_header(in, o); }),
                HasSubstr("member"))
        << member;
  }
}

// A double-quoted YAML key may span lines; the message quoting it must not (the fuzzer's find,
// now in its corpus). Keys are printed with control bytes escaped.
TEST(Readers, AKeyWithALineBreakIsQuotedOnOneLine) {
  const std::string text = slurp(std::string(FS_SOURCE_DIR) +
                                 "/tests/fuzz/problem_yaml/corpus/quoted_key_with_line_break.yaml");
  const std::string m = error_message(
      [&] { filtersynth::synthesis::parse_problem_file(text, "key.yaml"); }, "no error");
  EXPECT_EQ(m.rfind("key.yaml:11: ", 0), 0u) << m;
  EXPECT_THAT(m, HasSubstr("\\x0a: unknown key"));
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

// The fuzzer's contract (tests/fuzz/problem_yaml_fuzzer.cpp) on its corpus, in the ordinary test
// run: every input is read or refused with one line of at most 600 characters naming it.
TEST(Readers, EveryFuzzCorpusInputIsReadOrRefusedOnOneShortLine) {
  int inputs = 0;
  for (const auto& e :
       fs::directory_iterator(std::string(FS_SOURCE_DIR) + "/tests/fuzz/problem_yaml/corpus")) {
    SCOPED_TRACE(e.path().filename().string());
    const std::string m = error_message(
        [&] { filtersynth::synthesis::parse_problem_file(slurp(e.path()), "in.yaml"); });
    ++inputs;
    if (m.empty()) continue;
    EXPECT_EQ(m.rfind("in.yaml", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_LE(m.size(), 600u) << m;
  }
  EXPECT_GE(inputs, 10);
}

TEST(Readers, RecursionAndExpansionAreBounded) {
  using filtersynth::synthesis::evaluate_expression;
  EXPECT_THAT(error_message([] { evaluate_expression(std::string(300000, '(') + "1"); }),
              HasSubstr("nesting deeper than 200"));
  EXPECT_THAT(error_message([] { evaluate_expression(std::string(300000, '-') + "1"); }),
              HasSubstr("nesting deeper than 200"));
  std::string sum = "1";
  for (int i = 0; i < 100000; ++i) sum += "+1";
  EXPECT_THAT(error_message([&] { evaluate_expression(sum); }), HasSubstr("nesting deeper"));
  EXPECT_THAT(error_message([] { evaluate_expression("0x3"); }), HasSubstr("a number expected"));
  EXPECT_DOUBLE_EQ(evaluate_expression("2e3 - .5"), 1999.5);
  std::string bomb = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int k = 1; k < 9; ++k) {
    bomb += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int r = 0; r < 10; ++r) bomb += std::string(r ? ", " : "") + "*a" + std::to_string(k - 1);
    bomb += "]\n";
  }
  EXPECT_THAT(error_message([&] { filtersynth::synthesis::parse_problem_file(bomb, "bomb.yaml"); }),
              HasSubstr("max_nodes"));
  EXPECT_THAT(error_message([] {
                filtersynth::synthesis::parse_problem_file("plant: 1\nplant: 2\n", "dup.yaml");
              }),
              HasSubstr("dup.yaml:2: plant: each key once expected"));
  EXPECT_THAT(
      error_message([] { filtersynth::io::parse_json_text("{\"a\": 1, \"a\": 2}", "dup.json"); }),
      HasSubstr("duplicate key"));
  EXPECT_THAT(error_message([] { filtersynth::io::parse_json_text("[1e400]", "big.json"); }),
              HasSubstr("big.json: a finite number expected"));
}

}  // namespace
