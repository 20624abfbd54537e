#pragma once
// The small plant shared by design_test and search_test: 2 states, one Gauss-Markov sensor error,
// one fault channel, two outputs, scalar nonlinearities.

#include "filtersynth/theorem1/plant.hpp"

namespace filtersynth::testing {

using synthesis::Matrix;
using synthesis::Plant;
using synthesis::Vector;

// x (2 states), one Gauss-Markov sensor error, one fault channel, two outputs.
inline Plant small_plant() {
  Plant p;
  p.A = Matrix{{-0.5, 1.0}, {-1.0, -0.2}};
  p.G = Matrix{{0.1}, {0.0}};
  p.B = Matrix{{0.0}, {1.0}};
  p.C = Matrix{{1.0, 0.0}, {0.0, 1.0}};
  p.H = Matrix{{0.0}, {0.1}};
  p.D = Matrix{{1.0}, {0.0}};
  p.W = Matrix{{-0.1}};
  p.E = Matrix{{0.1}};
  p.B1 = Matrix{{0.2}, {0.1}};
  p.D1 = Matrix{{0.05}, {0.05}};
  p.Bf = Matrix{{1.0}, {0.0}};
  p.Df = Matrix{{0.0}, {1.0}};
  p.U1 = Matrix{{0.5, 0.0}};
  p.U2 = Matrix{{0.0, 0.5}};
  p.Cd = Matrix{{1.0, 1.0, 0.0, 0.0}};
  p.C2 = Matrix{{0.1, 0.1, 0.1, 0.1}};
  p.X0 = Vector::Constant(4, 0.1);
  return p;
}

}  // namespace filtersynth::testing
