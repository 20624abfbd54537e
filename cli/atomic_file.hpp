#pragma once
// Output files that are never half-written, never written through a symlink, and never an input:
// each one is staged in a unique temporary file beside the target (mkstemp, O_EXCL: an existing
// name is never reused), written, fsynced, given the mode the umask implies, and renamed over the
// target; the directory is fsynced after the rename.

#include <string>
#include <vector>

namespace filtersynth::cli {

/// Checks that `path` can take an output before any work starts: not empty, not ending in '/', its
/// directory exists, and it is either absent or a regular file (a symlink, FIFO, socket, device or
/// directory is refused) that is not one of `inputs` (same device and inode, so hard links and
/// `./x/../p.yaml` count as the input). @throws std::invalid_argument "PATH: what is wrong".
void check_output_path(const std::string& path, const std::vector<std::string>& inputs = {});

/// Writes `contents` to `path` atomically after check_output_path(path, inputs). Nothing of an
/// existing target is kept (not its mode, owner or links: a hard-linked target is unlinked from
/// the new file). @throws std::invalid_argument for a refused path, std::runtime_error naming the
/// path when writing fails (the temporary file is removed).
void write_file_atomically(const std::string& path, const std::string& contents,
                           const std::vector<std::string>& inputs = {});

/// A unique temporary file beside `target` for a writer that is not this process (gnuplot):
/// created empty by mkstemp, removed on destruction unless commit() renamed it over the target.
class StagedFile {
 public:
  /// Checks `target` as check_output_path does and creates the temporary file.
  explicit StagedFile(const std::string& target);
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile();
  /// The temporary file's name without its directory: ".TARGETNAME.XXXXXX" (mkstemp characters).
  std::string name() const;
  /// fsyncs the temporary file, sets its mode from the umask and renames it over the target.
  /// @throws std::runtime_error naming the target.
  void commit();

 private:
  std::string target_, tmp_;
  bool done_ = false;
};

}  // namespace filtersynth::cli
