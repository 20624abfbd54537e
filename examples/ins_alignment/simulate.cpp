// ins_simulate: one run of the INS simulator (models/ins_simulator.hpp) with a fault scenario of
// Table 1, written as a measurement CSV for the deployment example (examples/deploy).
// Usage: ins_simulate --out FILE.csv [--scenario gyro_z|accel_x|accel_y|accel_z|fault_free]
//                     [--duration S] [--rate HZ] [--seed N]
// Columns: t (s), f_N, f_E (m/s^2), w_E (rad/s) (ins_error_model.hpp conventions), then the true
// misalignment phi_N, phi_E, phi_D (rad) after the step.

#include "ins_experiment.hpp"

#include "filtersynth/models/earth.hpp"
#include "filtersynth/models/ins_simulator.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
  using namespace filtersynth;
  CLI::App app{
      "ins_simulate: a stationary-base INS run with a Table 1 fault, as a measurement CSV"};
  std::string out, scenario = "gyro_z";
  double duration = 300.0, rate = 100.0;
  std::uint64_t seed = 1000;
  app.add_option("--out", out, "Output CSV")->required();
  app.add_option("--scenario", scenario, "gyro_z, accel_x, accel_y, accel_z or fault_free");
  app.add_option("--duration", duration, "Seconds")->check(CLI::PositiveNumber);
  app.add_option("--rate", rate, "IMU rate, Hz")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "Random seed");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    models::InsSimConfig c;
    c.duration = duration, c.rate = rate, c.seed = seed;
    const double g = models::normal_gravity(c.latitude_deg * models::kDeg);
    bool found = false;
    for (const auto& sc : examples::paper_scenarios(g))
      if (sc.name == scenario) c.faults = sc.faults, found = true;
    if (!found)
      throw std::invalid_argument("--scenario: '" + scenario +
                                  "' is not one of gyro_z, accel_x, accel_y, accel_z, fault_free");
    const models::InsRecord rec = models::simulate_ins(c);
    const std::string tmp = out + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw std::runtime_error(out + ": cannot write");
    std::fprintf(f, "t,f_N,f_E,w_E,phi_N,phi_E,phi_D\n");
    for (size_t k = 0; k < rec.t.size(); ++k)
      std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", rec.t[k], rec.y[k][0],
                   rec.y[k][1], rec.y[k][2], rec.phi[k][0], rec.phi[k][1], rec.phi[k][2]);
    if (std::fclose(f) != 0 || std::rename(tmp.c_str(), out.c_str()) != 0)
      throw std::runtime_error(out + ": cannot write");
    std::printf("wrote %s (%zu samples, scenario %s)\n", out.c_str(), rec.t.size(),
                scenario.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ins_simulate: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
