#include "gnuplot.hpp"

#include "atomic_file.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace filtersynth::cli {

void plot_with_gnuplot(const std::string& script, const std::string& tmp, const std::string& png) {
  check_output_path(png);
  // gnuplot opens `tmp` itself and would write through a symlink or into someone's file there.
  struct stat st {};
  if (::lstat(tmp.c_str(), &st) == 0)
    throw std::invalid_argument(png + ": the staging name " + tmp +
                                " exists already; remove it (nothing was written)");
  FILE* p = popen("gnuplot 2>&1", "w");
  if (!p) throw std::runtime_error("cannot start gnuplot for " + png + " (install gnuplot-nox)");
  std::fputs(script.c_str(), p);
  if (pclose(p) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("gnuplot failed while writing " + png);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, png, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(png +
                             ": cannot move the finished picture into place: " + ec.message());
  }
}

}  // namespace filtersynth::cli
