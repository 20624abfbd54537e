// libFuzzer target: the YAML problem reader with its expression language and matrix helpers.
// Any input must either give a valid problem (whose plant augments and whose nonlinearities
// evaluate) or throw std::invalid_argument with one line that names the input; no other
// exception (YAML, bad_alloc, out_of_range) may escape, nesting and aliases are bounded.
#include "filtersynth/io/problem_file.hpp"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace filtersynth::synthesis;
  InputLimits limits;
  limits.max_matrix_size = 64, limits.max_entries = 1 << 14, limits.max_nodes = 1 << 14;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ProblemFile pf = parse_problem_file(text, "fuzz.yaml", limits);
    const AugmentedSystem sys = augment(pf.plant);
    if (sys.Abar.rows() != pf.plant.n_aug()) std::abort();
    if (pf.g) (void)pf.g(Vector::Zero(pf.plant.nx()));
    if (pf.h) (void)pf.h(Vector::Zero(pf.plant.nx()));
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz.yaml", 0) != 0 || m.find('\n') != std::string::npos || m.size() > 600)
      std::abort();
  }
  return 0;
}
