#pragma once
// The checkpoint of a sweep: DIR/journal.jsonl, JSON lines. The first line holds the plan
// ({"filtersynth_sweep_journal": 1, "plan": ...}); each further line is the row of one finished
// point ({"index": k, "status": ..., ...}), appended with one write() and fsync'd as the point
// arrives, so a SIGKILL loses at most the line being written. Reading cuts a torn last line.
// While a sweep runs it holds an exclusive flock on the file, so two sweeps cannot share a DIR.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace filtersynth::cli {

/// An open journal: the finished points read from it, and appending new ones.
class SweepJournal {
 public:
  /// The journal's path in a sweep directory.
  static std::string path_in(const std::string& dir);

  /// Creates DIR/journal.jsonl holding `plan` (fsync'd, with its directory).
  /// @throws std::runtime_error when it exists already (pointing at --resume) or cannot be made.
  static SweepJournal create(const std::string& dir, const nlohmann::json& plan);
  /// Opens an existing journal for resuming, keeping every complete row (the first one for an
  /// index that occurs twice). A last line without its newline
  /// that is not a complete row is cut off (torn by a kill); a bad line elsewhere is an error.
  /// @throws std::invalid_argument naming the file and line when it is not a sweep journal.
  static SweepJournal open(const std::string& dir);

  SweepJournal(SweepJournal&& other) noexcept;
  SweepJournal& operator=(SweepJournal&&) = delete;
  SweepJournal(const SweepJournal&) = delete;
  ~SweepJournal();

  /// The plan stored in the header.
  const nlohmann::json& plan() const { return plan_; }
  /// Finished points by index (as appended: the row without changes).
  const std::map<size_t, nlohmann::json>& rows() const { return rows_; }
  /// Bytes of a torn last line that open() cut off (0 when the file ended cleanly).
  size_t torn_bytes() const { return torn_bytes_; }
  /// Checks that every row's index is below `points`, the plan's point count.
  /// @throws std::invalid_argument naming the journal when one is not.
  void check_indices(size_t points) const;

  /// Appends rows (objects with an unsigned "index"), one line each, in one write, then fsyncs
  /// once (a group commit: a burst of results costs one fsync).
  /// @throws std::runtime_error naming the journal when the write or the fsync fails.
  void append(const std::vector<nlohmann::json>& rows);

 private:
  SweepJournal(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
  nlohmann::json plan_;
  std::map<size_t, nlohmann::json> rows_;
  size_t torn_bytes_ = 0;
};

}  // namespace filtersynth::cli
