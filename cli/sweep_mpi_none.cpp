// `sweep --mpi` in a build without MPI: the option exists, and says why it cannot run.
#include "sweep_mpi.hpp"

#include <stdexcept>

namespace filtersynth::cli {

bool sweep_mpi_available() {
  return false;
}

int run_mpi_sweep(const SweepRequest&, int) {
  throw std::invalid_argument(
      "sweep: --mpi: this filtersynth was built without MPI (CMake found none); install "
      "libopenmpi-dev and "
      "reconfigure, or run the sweep without --mpi");
}

}  // namespace filtersynth::cli
