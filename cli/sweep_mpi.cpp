#include "sweep_mpi.hpp"

// The C interface only: the deprecated C++ bindings do not compile warning-free.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <thread>

namespace filtersynth::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// Rank 0 -> worker: start (the input is valid), abort (it is not), a task, or stop (one slot).
// Worker -> rank 0: ready (one free slot) or a result row (which also frees its slot).
enum Tag : int { kStart = 1, kAbort = 2, kTask = 3, kStop = 4, kReady = 5, kResult = 6 };

struct Message {
  int source = 0, tag = 0;
  std::string text;
};

void send(const std::string& text, int dest, int tag) {
  MPI_Send(text.data(), int(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

// Waits for the next message from `source` (MPI_ANY_SOURCE for all) by polling: a blocking
// receive would spin at 100% of a core, which rank 0 and idle workers should leave to solves.
Message receive(int source) {
  MPI_Status st;
  int flag = 0;
  auto pause = std::chrono::microseconds(5);
  for (;;) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(1000));
  }
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  Message m{st.MPI_SOURCE, st.MPI_TAG, std::string(size_t(n), '\0')};
  MPI_Recv(m.text.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

// MPI_Init for this scope; MPI_Finalize at its end, also when an exception leaves it.
class MpiScope {
 public:
  MpiScope() {
    int done = 0;
    MPI_Initialized(&done);
    if (!done) MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiScope() {
    int done = 0;
    MPI_Finalized(&done);
    if (!done) MPI_Finalize();
  }
  MpiScope(const MpiScope&) = delete;
  MpiScope& operator=(const MpiScope&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

int run_worker(int jobs) {
  if (receive(0).tag == kAbort) return 2;
  ChildPool pool(child_executable());
  auto take_reply = [&pool] {
    const Message m = receive(0);
    if (m.tag == kTask) pool.start(task_from_json(json::parse(m.text)));
  };
  for (int j = 0; j < jobs; ++j) send("", 0, kReady);
  for (int j = 0; j < jobs; ++j) take_reply();
  while (pool.running() > 0) {
    const json row = pool.wait_one();
    if (row.is_null()) continue;
    send(row.dump(), 0, kResult);
    take_reply();
  }
  return 0;
}

// Rank 0 once the session is prepared: answers each ready or result message with the next
// point or a stop, until every worker slot has been stopped.
int schedule(SweepSession& session, int workers, int jobs) {
  const std::vector<size_t>& todo = session.todo();
  size_t next = 0, results = 0;
  const int slots = workers * jobs;
  int stopped = 0;
  Clock::duration busy{}, journal{};
  const Clock::time_point start = Clock::now();
  while (stopped < slots) {
    const Message m = receive(MPI_ANY_SOURCE);
    const Clock::time_point t0 = Clock::now();
    if (m.tag == kResult) {
      const json row = json::parse(m.text);
      const Clock::time_point j0 = Clock::now();
      session.record(row);
      journal += Clock::now() - j0;
      ++results;
    }
    if (next < todo.size()) {
      send(task_to_json(session.task(todo[next++])).dump(), m.source, kTask);
    } else {
      send("", m.source, kStop);
      ++stopped;
    }
    busy += Clock::now() - t0;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const double per =
      results ? std::chrono::duration<double, std::micro>(busy).count() / double(results) : 0.0;
  const double per_journal =
      results ? std::chrono::duration<double, std::micro>(journal).count() / double(results) : 0.0;
  std::fprintf(stderr,
               "sweep --mpi: %d worker ranks x %d jobs; rank 0 busy %.1f us per point (journal "
               "write + fsync %.1f us), "
               "%.2f%% of %.2f s; %zu points\n",
               workers, jobs, per, per_journal,
               wall > 0 ? 100.0 * std::chrono::duration<double>(busy).count() / wall : 0.0, wall,
               results);
  return session.finish(false);
}

int run_rank0(const SweepRequest& request, int size, int jobs) {
  std::optional<SweepSession> session;
  try {
    session.emplace(SweepSession::prepare(request));
  } catch (...) {
    for (int w = 1; w < size; ++w) send("", w, kAbort);
    throw;
  }
  for (int w = 1; w < size; ++w) send("", w, kStart);
  try {
    return schedule(*session, size - 1, jobs);
  } catch (const std::exception& e) {
    // The workers wait for answers that will not come: end the whole job.
    std::fprintf(stderr, "filtersynth: error: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
    return 2;
  }
}

}  // namespace

bool sweep_mpi_available() {
  return true;
}

int run_mpi_sweep(const SweepRequest& request, int jobs_per_rank) {
  const MpiScope mpi;
  if (mpi.size() < 2)
    throw std::invalid_argument(
        "sweep: --mpi needs at least 2 ranks (rank 0 schedules, the others solve): start it with "
        "`mpirun -np K filtersynth sweep ... --mpi` (K >= 2), or run without --mpi");
  const int jobs = std::max(1, jobs_per_rank);
  if (mpi.rank() != 0) {
    try {
      return run_worker(jobs);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "filtersynth: error: rank %d: %s\n", mpi.rank(), e.what());
      MPI_Abort(MPI_COMM_WORLD, 2);
      return 2;
    }
  }
  return run_rank0(request, mpi.size(), jobs);
}

}  // namespace filtersynth::cli
