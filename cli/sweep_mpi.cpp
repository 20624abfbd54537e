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
#include <vector>

#include <time.h>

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

Message take(const MPI_Status& st) {
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  Message m{st.MPI_SOURCE, st.MPI_TAG, std::string(size_t(n), '\0')};
  MPI_Recv(m.text.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

// A message from anyone that has arrived already, or none.
std::optional<Message> try_receive() {
  MPI_Status st;
  int flag = 0;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  return flag ? std::optional<Message>(take(st)) : std::nullopt;
}

// Waits for the next message from `source` (MPI_ANY_SOURCE for all) by polling: a blocking
// receive would spin at 100% of a core, which rank 0 and idle workers should leave to solves.
Message receive(int source) {
  MPI_Status st;
  int flag = 0;
  auto pause = std::chrono::microseconds(5);
  for (;;) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) return take(st);
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(1000));
  }
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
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
  ChildPool pool(child_executable(), jobs);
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

// What rank 0 spends, summed over the sweep.
struct SchedulerCost {
  // Wall time handling messages; of it, the journal's write + fsync and the MPI sends/probes.
  Clock::duration busy{}, journal{}, mpi{};
  double cpu = 0;  // CPU seconds of the scheduling thread (user + system)
  size_t results = 0, batches = 0;

  void print(int workers, int jobs, double wall) const {
    const double n = results ? double(results) : 1.0;
    std::fprintf(stderr,
                 "sweep --mpi: %d worker ranks x %d jobs; rank 0 per point: busy %.1f us wall, "
                 "%.1f us CPU; of the wall time journal write + fsync %.1f us (%.2f points per "
                 "fsync), MPI send/probe %.1f us; busy %.2f%% of %.2f s; %zu points\n",
                 workers, jobs, std::chrono::duration<double, std::micro>(busy).count() / n,
                 1e6 * cpu / n, std::chrono::duration<double, std::micro>(journal).count() / n,
                 batches ? double(results) / double(batches) : 0.0,
                 std::chrono::duration<double, std::micro>(mpi).count() / n,
                 wall > 0 ? 100.0 * std::chrono::duration<double>(busy).count() / wall : 0.0, wall,
                 results);
  }
};

// Rank 0 once the session is prepared: answers each ready or result message with the next
// point or a stop, until every worker slot has been stopped. Messages that arrived together are
// handled together, their rows journaled with one fsync (a group commit), then answered.
int schedule(SweepSession& session, int workers, int jobs) {
  const std::vector<size_t>& todo = session.todo();
  size_t next = 0;
  const int slots = workers * jobs;
  int stopped = 0;
  SchedulerCost cost;
  const Clock::time_point start = Clock::now();
  std::vector<Message> batch;
  std::vector<json> rows;
  while (stopped < slots) {
    batch.assign(1, receive(MPI_ANY_SOURCE));
    const Clock::time_point t0 = Clock::now();
    const double c0 = cpu_seconds();
    Clock::time_point m0 = Clock::now();
    while (batch.size() < 256)
      if (auto m = try_receive())
        batch.push_back(std::move(*m));
      else
        break;
    cost.mpi += Clock::now() - m0;
    rows.clear();
    for (const Message& m : batch)
      if (m.tag == kResult) rows.push_back(json::parse(m.text));
    if (!rows.empty()) {
      const Clock::time_point j0 = Clock::now();
      session.record(rows);
      cost.journal += Clock::now() - j0;
      cost.results += rows.size(), ++cost.batches;
    }
    std::vector<std::string> replies;
    for (size_t i = 0; i < batch.size(); ++i)
      replies.push_back(next < todo.size() ? task_to_json(session.task(todo[next++])).dump() : "");
    m0 = Clock::now();
    for (size_t i = 0; i < batch.size(); ++i) {
      send(replies[i], batch[i].source, replies[i].empty() ? kStop : kTask);
      stopped += replies[i].empty();
    }
    cost.mpi += Clock::now() - m0;
    cost.busy += Clock::now() - t0;
    cost.cpu += cpu_seconds() - c0;
  }
  cost.print(workers, jobs, std::chrono::duration<double>(Clock::now() - start).count());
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
