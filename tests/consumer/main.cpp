// Uses the installed filters and models libraries the way an outside project would, and checks
// closed forms: the filter discretisation of s' = -a s + b u, Phi = exp(-a dt); normal gravity at
// the equator, 9.7803253359 m/s^2 (WGS-84). The synthesis library is exercised by the quickstart
// example built beside it (CMakeLists.txt).
#include "filtersynth/filters/adft_filter.hpp"
#include "filtersynth/models/earth.hpp"

#include <cmath>
#include <cstdio>

int main() {
  int failures = 0;
  filtersynth::filters::AdftContinuous c;
  c.M = Eigen::MatrixXd::Constant(1, 1, -2.0);
  c.Gc = Eigen::MatrixXd::Constant(1, 1, 1.0);
  const auto d = filtersynth::filters::discretise(c, 0.1);
  if (std::abs(d.Phi(0, 0) - std::exp(-0.2)) > 1e-15)
    ++failures, std::printf("Phi %.17g\n", d.Phi(0, 0));
  if (std::abs(filtersynth::models::normal_gravity(0.0) - 9.7803253359) > 1e-8)
    ++failures, std::printf("gravity\n");
  std::printf("consumer: %s\n", failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}
