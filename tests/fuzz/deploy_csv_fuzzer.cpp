// libFuzzer target: the deployment example's measurement CSV reader. Any input must either parse
// into rows with finite, increasing time stamps or throw std::invalid_argument with a one-line
// message that names the input.
#include "measurements_csv.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto rows = deploy::parse_measurements<3>(text, "fuzz.csv");
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (!std::isfinite(rows[k].t) || (k > 0 && !(rows[k].t > rows[k - 1].t))) std::abort();
      for (double y : rows[k].y)
        if (!std::isfinite(y)) std::abort();
    }
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz.csv", 0) != 0 || m.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
