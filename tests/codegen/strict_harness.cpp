// Compiled once per generated class and Scalar, with FS_HEADER (the header), FS_CLASS (the class
// template, namespace-qualified), FS_SCALAR, FS_ENTRY (the codegen_harness function) and, for the
// INS, FS_INS_LABELS (the accessors named in paper.yaml's labels block).
#include FS_HEADER

#include "strict_harness.hpp"

#include <array>
#include <cmath>

namespace {

using Scalar = FS_SCALAR;
using Filter = FS_CLASS<Scalar>;

std::array<Scalar, Filter::kOutputs> measurement(const double* y) {
  std::array<Scalar, Filter::kOutputs> out{};
  for (std::size_t i = 0; i < Filter::kOutputs; ++i) out[i] = static_cast<Scalar>(y[i]);
  return out;
}

std::array<Scalar, Filter::kStates> start(const double* x0) {
  std::array<Scalar, Filter::kStates> s{};
  for (std::size_t i = 0; i < Filter::kStates; ++i)
    s[i] = x0 ? static_cast<Scalar>(x0[i]) : Scalar(0);
  return s;
}

std::size_t run(const double* x0, const double* y, const double* dt, std::size_t steps,
                double* out) {
  Filter f;
  f.reset(start(x0));
  for (std::size_t k = 0; k < steps; ++k) {
    f.step(measurement(y + k * Filter::kOutputs), static_cast<Scalar>(dt[k]));
    const std::array<Scalar, Filter::kStates>& s = f.state();
    for (std::size_t i = 0; i < Filter::kStates; ++i)
      out[k * Filter::kStates + i] = static_cast<double>(s[i]);
  }
  return f.rejected_steps();
}

int check_accessors(const double* y, std::size_t steps, double dt) {
  Filter f;
  for (std::size_t k = 0; k < steps; ++k)
    f.step(measurement(y + k * Filter::kOutputs), static_cast<Scalar>(dt));
  const std::array<Scalar, Filter::kStates> s = f.state();
  int bad = 0;
  const auto x = f.plant_state();
  const auto w = f.disturbance();
  const auto wf = f.fault();
  for (std::size_t i = 0; i < Filter::kPlantStates; ++i) bad += !(x[i] == s[i]);
  for (std::size_t i = 0; i < Filter::kDisturbances; ++i)
    bad += !(w[i] == s[Filter::kPlantStates + i]);
  for (std::size_t i = 0; i < wf.size(); ++i)
    bad += !(wf[i] == s[Filter::kPlantStates + Filter::kDisturbances + i]);
#ifdef FS_INS_LABELS
  const auto a = f.angles();
  const auto e = f.sensor_errors();
  const auto ff = f.faults();
  for (std::size_t i = 0; i < 3; ++i) bad += !(a[i] == s[i]);
  for (std::size_t i = 0; i < 5; ++i) bad += !(e[i] == s[3 + i]);
  bad += !(ff[0] == s[8]);
  bad += !(f.phi_N() == s[0]) + !(f.phi_E() == s[1]) + !(f.phi_D() == s[2]);
  bad += !(f.eps_N() == s[3]) + !(f.eps_E() == s[4]) + !(f.eps_D() == s[5]) +
         !(f.nabla_N() == s[6]) + !(f.nabla_E() == s[7]);
  bad += !(f.fault_eps_D() == s[8]);
#endif
  const std::array<Scalar, Filter::kOutputs> yl = measurement(y + (steps - 1) * Filter::kOutputs);
  const auto yh = f.predicted_output();
  const auto r = f.residual(yl);
  for (std::size_t i = 0; i < Filter::kOutputs; ++i) bad += !(r[i] == yl[i] - yh[i]);
  for (std::size_t i = 0; i < Filter::kStates; ++i) bad += !std::isfinite(s[i]);
  return bad;
}

void predicted_output(const double* x0, double* out) {
  Filter f;
  f.reset(start(x0));
  const auto yh = f.predicted_output();
  for (std::size_t i = 0; i < Filter::kOutputs; ++i) out[i] = static_cast<double>(yh[i]);
}

}  // namespace

codegen_harness::Harness codegen_harness::FS_ENTRY() {
  return {FS_NAME,
          {Filter::kStates, Filter::kOutputs, Filter::kPlantStates, Filter::kDisturbances,
           Filter::kFaults, Filter::kInputs, static_cast<double>(Filter::kNominalDt)},
          &run,
          &check_accessors,
          &predicted_output};
}
