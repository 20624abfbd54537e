#pragma once
// `filtersynth sweep ... --mpi`, started by `mpirun -np K` or `srun`: one MPI job whose rank 0
// schedules and ranks 1..K-1 solve. Rank 0 prepares the session (plan, checks, journal) exactly
// as a local run does, then answers every worker message with the next point or "stop", one
// point at a time (self-scheduling: point costs differ 100x, so no static split), journals each
// returned row as it arrives and writes the outputs. Workers run each point as the same `synth`
// child process the local run uses (sweep_point_runner.hpp), `--jobs` at a time, and send back
// its row; so the rows, and sweep.csv, sweep.json and the plot, are those of a local run. Rank 0
// waits by polling (MPI_Iprobe with a sleep that grows to 1 ms) so it leaves its core to the
// workers. The result files DIR/runs/*.json are written where the workers run: DIR should be on
// a shared file system for them (sweep.csv and sweep.json need only rank 0's DIR).
//
// Compiled from sweep_mpi.cpp when CMake finds MPI, else from sweep_mpi_none.cpp.

#include "sweep_session.hpp"

namespace filtersynth::cli {

/// Whether this build has `sweep --mpi`.
bool sweep_mpi_available();

/// Runs the sweep as one MPI job; every rank calls it with the same arguments (the same command
/// line). Initialises and finalises MPI. Rank 0 prints what a local run prints, and on stderr the
/// scheduling figures (rank 0's time per point). Returns this rank's exit status (rank 0:
/// SweepSession::finish's; workers: 0, or 2 when rank 0 refused the input).
/// @throws std::invalid_argument without MPI in the build, with fewer than 2 ranks, or (rank 0)
/// on invalid input.
int run_mpi_sweep(const SweepRequest& request, int jobs_per_rank);

}  // namespace filtersynth::cli
