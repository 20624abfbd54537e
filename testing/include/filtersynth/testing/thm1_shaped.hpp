#pragma once
// Random plants in the shape of the paper's augmented error system (23), for benchmarks:
// n = nx + nw + nf augmented states (plant, Markov sensor errors, one fault integrator per
// channel).

#include "filtersynth/theorem1/lmi29.hpp"

namespace filtersynth::benchmarks {

/// Theorem 1 matrices of a random plant with `n` augmented states (n >= 4), H-infinity supply
/// rate (Q = -I, S = 0, R = 2 gamma I). Deterministic for a given seed.
synthesis::Theorem1Matrices random_theorem1_plant(int n, unsigned seed);

}  // namespace filtersynth::benchmarks
