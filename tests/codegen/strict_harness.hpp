#pragma once
// The boundary between the GoogleTest suite and the generated filters. Each generated header is
// compiled in its own translation unit (strict_harness.cpp) with the flags
// (-std=c++17 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Werror), in float and in
// double; this header passes them too and includes only <cstddef>.

#include <cstddef>

namespace codegen_harness {

/// The class's compile-time sizes.
struct Sizes {
  std::size_t states, outputs, plant_states, disturbances, faults, inputs;
  double nominal_dt;
};

/// A generated class instantiated for one Scalar, behind plain functions. None allocates.
struct Harness {
  const char* name;
  Sizes sizes;
  /// reset(x0), then step(y_k, dt_k) for k < steps; writes state() after every step into
  /// out[k * states + i]. y is steps x outputs, row-major. Returns rejected_steps().
  std::size_t (*run)(const double* x0, const double* y, const double* dt, std::size_t steps,
                     double* out);
  /// Checks the accessors against state() after a short run: plant_state(), disturbance(),
  /// fault(), the labelled ones, residual() = y - predicted_output(). Returns the number of
  /// mismatches (0 expected).
  int (*check_accessors)(const double* y, std::size_t steps, double dt);
  /// y^ = predicted_output() after reset(x0) (outputs entries).
  void (*predicted_output)(const double* x0, double* out);
};

// One per generated class and Scalar (tests/CMakeLists.txt builds them).
Harness ins_double();
Harness ins_float();
Harness random1_double();
Harness random1_float();
Harness random2_double();
Harness random2_float();
Harness random3_double();
Harness random3_float();

}  // namespace codegen_harness
