#include "gnuplot.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace filtersynth::cli {

void plot_with_gnuplot(const std::string& script, const std::string& tmp, const std::string& png) {
  FILE* p = popen("gnuplot 2>&1", "w");
  if (!p) throw std::runtime_error("cannot start gnuplot for " + png + " (install gnuplot-nox)");
  std::fputs(script.c_str(), p);
  if (pclose(p) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("gnuplot failed while writing " + png);
  }
  std::filesystem::rename(tmp, png);
}

}  // namespace filtersynth::cli
