// deploy: what a flight computer's integration of a generated filter looks like. It includes the
// generated header and the standard library, nothing of filtersynth.
// Usage: deploy MEASUREMENTS.csv [ESTIMATES.csv]
//   MEASUREMENTS.csv: a header line, then rows "t, y_1, ..., y_p[, anything else]" with t in s
//   (increasing) and y in the plant's units (for the INS: f_N, f_E in m/s^2, w_E in rad/s; what
//   ins_simulate writes). Each step uses dt = t_k - t_{k-1} (the first one the nominal step;
//   within 1 ns of the nominal step counts as the nominal step).
//   ESTIMATES.csv: t and the filter state after every step.
// Prints the final misalignment (deg), the sensor-error and fault estimates. Exit status 2 on a
// file that cannot be read or a malformed row (named by line), with nothing written.
#include "measurements_csv.hpp"
#include "nav/InsAdftFilter.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Filter = nav::InsAdftFilter<double>;
using Row = deploy::Measurement<Filter::kOutputs>;

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "deploy: error: %s\n", message.c_str());
  std::exit(2);
}

// The measurement file: a regular file (a FIFO would block, a directory is not data) of at most
// 256 MB, parsed by deploy::parse_measurements.
std::vector<Row> read_measurements(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(path + ": cannot open (no such file)");
  if (S_ISDIR(st.st_mode)) fail(path + ": a measurement file expected, a directory found");
  if (!S_ISREG(st.st_mode)) fail(path + ": a regular file expected, a FIFO or device found");
  if (st.st_size > (256L << 20))
    fail(path + ": at most 256 MB expected, " + std::to_string(st.st_size) + " bytes found");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return deploy::parse_measurements<Filter::kOutputs>(text.str(), path);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

// The estimates file, written atomically: refused if it exists and is not a regular file or is
// the input; staged in a unique temporary file (mkstemp) beside it, fsynced, renamed.
void write_estimates(const std::string& path, const std::string& input, const std::string& csv) {
  struct stat st {
  }, in{};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      fail(path +
           ": a regular file (or a new name) expected for the estimates, a link, FIFO, device or "
           "directory found");
    if (::stat(input.c_str(), &in) == 0 && in.st_dev == st.st_dev && in.st_ino == st.st_ino)
      fail(path + ": the estimates would overwrite the input " + input);
  }
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  std::string tmp =
      (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + ".deploy.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail(path + ": cannot create a temporary file in " + dir);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  bool ok = ::fchmod(fd, mode_t(0666) & ~mask) == 0;
  for (std::size_t done = 0; ok && done < csv.size();) {
    const ssize_t n = ::write(fd, csv.data() + done, csv.size() - done);
    ok = n > 0;
    if (ok) done += std::size_t(n);
  }
  ok = ::fsync(fd) == 0 && ok;
  ok = ::close(fd) == 0 && ok;
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    fail(path + ": cannot write");
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: deploy MEASUREMENTS.csv [ESTIMATES.csv]\n");
    return 2;
  }
  const std::vector<Row> rows = read_measurements(argv[1]);
  if (argc == 3) {  // refuse a bad output path before the run, not after it
    struct stat st {
    }, in{};
    const std::string out = argv[2];
    const std::size_t slash = out.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : out.substr(0, slash + 1);
    if (out.empty() || out.back() == '/' || ::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      fail(out + ": a file name in an existing directory expected");
    if (::lstat(out.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      fail(out +
           ": a regular file (or a new name) expected for the estimates, a link, FIFO, device or "
           "directory found");
    if (::lstat(out.c_str(), &st) == 0 && ::stat(argv[1], &in) == 0 && in.st_dev == st.st_dev &&
        in.st_ino == st.st_ino)
      fail(out + ": the estimates would overwrite the input " + argv[1]);
  }
  Filter filter;  // starts at zero misalignment, zero sensor error, no fault
  std::string csv = "t";
  for (std::size_t i = 0; i < Filter::kStates; ++i) csv += ",s" + std::to_string(i + 1);
  csv += "\n";
  double t_prev = rows.front().t - Filter::kNominalDt;
  char buf[64];
  for (const Row& r : rows) {
    // Time stamps carry rounding (t = k / rate printed in decimal): a step within 1 ns of the
    // nominal one is the nominal one, so Phi and Gamma are not recomputed for clock noise.
    double dt = r.t - t_prev;
    if (std::fabs(dt - Filter::kNominalDt) <= 1e-9) dt = Filter::kNominalDt;
    filter.step(r.y, dt);
    t_prev = r.t;
    std::snprintf(buf, sizeof buf, "%.17g", r.t);
    csv += buf;
    for (double s : filter.state()) {
      std::snprintf(buf, sizeof buf, ",%.17g", s);
      csv += buf;
    }
    csv += "\n";
  }
  if (argc == 3) write_estimates(argv[2], argv[1], csv);
  const double deg = 180.0 / 3.14159265358979323846;
  std::printf("%zu steps, %zu rejected, t = %.3f s\n", rows.size(), filter.rejected_steps(),
              rows.back().t);
  std::printf("misalignment (deg): phi_N %.6f  phi_E %.6f  phi_D %.6f\n", filter.phi_N() * deg,
              filter.phi_E() * deg, filter.phi_D() * deg);
  std::printf("gyro drift estimates (deg/h): %.4f %.4f %.4f\n", filter.eps_N() * deg * 3600,
              filter.eps_E() * deg * 3600, filter.eps_D() * deg * 3600);
  std::printf("accelerometer bias estimates (ug): %.1f %.1f\n", filter.nabla_N() / 9.80665e-6,
              filter.nabla_E() / 9.80665e-6);
  std::printf("fault estimate, down gyro (deg/h): %.4f\n", filter.fault_eps_D() * deg * 3600);
  return 0;
}
