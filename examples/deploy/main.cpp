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
#include "nav/InsAdftFilter.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Filter = nav::InsAdftFilter<double>;

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "deploy: error: %s\n", message.c_str());
  std::exit(2);
}

struct Row {
  double t;
  std::array<double, Filter::kOutputs> y;
};

std::vector<Row> read_measurements(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line))
    fail(path + ": empty file (a header line and rows t, y_1..y_" +
         std::to_string(Filter::kOutputs) + " expected)");
  std::vector<Row> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',') && v.size() < 1 + Filter::kOutputs) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0')
        fail(path + ":" + std::to_string(number) + ": '" + cell + "' is not a number");
      v.push_back(x);
    }
    if (v.size() < 1 + Filter::kOutputs)
      fail(path + ":" + std::to_string(number) + ": " + std::to_string(1 + Filter::kOutputs) +
           " columns (t, y) expected, found " + std::to_string(v.size()));
    Row r{v[0], {}};
    for (std::size_t i = 0; i < Filter::kOutputs; ++i) r.y[i] = v[1 + i];
    if (!rows.empty() && !(r.t > rows.back().t))
      fail(path + ":" + std::to_string(number) + ": time " + cell + " does not increase");
    rows.push_back(r);
  }
  if (rows.empty()) fail(path + ": no measurement rows");
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: deploy MEASUREMENTS.csv [ESTIMATES.csv]\n");
    return 2;
  }
  const std::vector<Row> rows = read_measurements(argv[1]);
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
  if (argc == 3) {
    const std::string tmp = std::string(argv[2]) + ".tmp";
    std::ofstream out(tmp);
    out << csv;
    out.close();
    if (!out || std::rename(tmp.c_str(), argv[2]) != 0) {
      std::remove(tmp.c_str());
      fail(std::string(argv[2]) + ": cannot write");
    }
  }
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
