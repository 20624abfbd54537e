// libFuzzer target: the SDPA reader. Any input must either parse into a valid problem that
// survives a write/read round trip unchanged, or throw std::invalid_argument with one line that
// names the input. Small limits keep each run fast; the limit checks themselves are exercised.
#include "filtersynth/lmi/sdpa.hpp"

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace filtersynth::synthesis;
  InputLimits limits;
  limits.max_variables = 64, limits.max_blocks = 64, limits.max_block_size = 64;
  limits.max_dense_entries = 1 << 14, limits.max_incidence = 1 << 12, limits.max_entries = 1 << 12;
  const std::string text(reinterpret_cast<const char*>(data), size);
  SdpProblem p;
  try {
    p = read_sdpa_text(text, "fuzz.dat-s", limits);
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz.dat-s", 0) != 0 || m.find('\n') != std::string::npos || m.size() > 600)
      std::abort();
    return 0;
  }
  std::ostringstream out;
  write_sdpa(p, out);
  const SdpProblem q = read_sdpa_text(out.str(), "round trip", limits);
  if (q.num_variables() != p.num_variables() || q.blocks.size() != p.blocks.size()) std::abort();
  for (size_t b = 0; b < p.blocks.size(); ++b)
    if (q.blocks[b].size != p.blocks[b].size || (q.blocks[b].data - p.blocks[b].data).norm() != 0)
      std::abort();
  if (q.c != p.c) std::abort();
  return 0;
}
