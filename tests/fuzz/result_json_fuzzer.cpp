// libFuzzer target: the result-JSON reader used by certify and codegen. Any input must either be
// read back with every matrix of the size its dimensions imply, or throw std::invalid_argument
// with one line; no library exception (nlohmann::json, bad_alloc) may escape.
#include "filtersynth/io/result_json.hpp"

#include "fuzz_support.hpp"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

using filtersynth::fuzz::check_message;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace filtersynth;
  synthesis::InputLimits limits;
  limits.max_matrix_size = 64, limits.max_nodes = 1 << 14;
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  try {
    j = io::parse_json_text(text, "fuzz.json", limits);
  } catch (const std::invalid_argument& e) {
    check_message(e);
    return 0;
  }
  try {
    const io::CertifyInput in = io::certify_input_from_result(j, limits);
    const long N = in.system.Abar.rows(), p = in.system.Cbar.rows();
    if (in.Lbar.rows() != N || in.Lbar.cols() != p || in.P1.rows() != N || in.R1.cols() != p)
      std::abort();
  } catch (const std::invalid_argument& e) {
    check_message(e);
  }
  try {
    const io::FilterData f = io::filter_data_from_result(j, limits);
    if (f.Lbar.rows() != f.plant.n_aug() || f.Lbar.cols() != f.plant.p()) std::abort();
  } catch (const std::invalid_argument& e) {
    check_message(e);
  }
  return 0;
}
