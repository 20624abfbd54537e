#include "atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace filtersynth::cli {
namespace {

namespace fs = std::filesystem;

std::string directory_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string kind_of(mode_t m) {
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  return "not a regular file";
}

mode_t umask_mode() {
  const mode_t old = ::umask(0);
  ::umask(old);
  return mode_t(0666) & ~old;
}

[[noreturn]] void fail_io(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what + " (" + std::strerror(errno) + ")");
}

// Creates the unique temporary file beside `path`; returns its descriptor and sets *tmp.
int make_temp(const std::string& path, std::string* tmp) {
  const fs::path p(path);
  std::string pattern = (p.parent_path() / ("." + p.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());  // O_CREAT | O_EXCL: never an existing file or link
  if (fd < 0) fail_io(path, "cannot create a temporary file in " + directory_of(path));
  *tmp = pattern;
  return fd;
}

void sync_directory(const std::string& path) {
  const int dfd = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

void finish(int fd, const std::string& tmp, const std::string& path) {
  if (::fchmod(fd, umask_mode()) != 0 || ::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    errno = e;
    fail_io(path, "cannot finish the temporary file");
  }
  ::close(fd);
  try {
    check_output_path(path);  // again at the last moment: refuse a link or FIFO put there meanwhile
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    errno = e;
    fail_io(path, "cannot move the finished file into place");
  }
  sync_directory(path);
}

}  // namespace

void check_output_path(const std::string& path, const std::vector<std::string>& inputs) {
  if (path.empty()) throw std::invalid_argument("an output path expected, an empty one found");
  if (path.back() == '/')
    throw std::invalid_argument(path + ": a file name expected, a directory path found");
  struct stat dir {};
  const std::string d = directory_of(path);
  if (::stat(d.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode))
    throw std::invalid_argument(path + ": the directory " + d + " does not exist");
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw std::invalid_argument(path + ": cannot be inspected (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode))
    throw std::invalid_argument(path +
                                ": a regular file (or a new name) expected for the output, " +
                                kind_of(st.st_mode) + " found");
  for (const auto& in : inputs) {
    struct stat is {};
    if (::stat(in.c_str(), &is) == 0 && is.st_dev == st.st_dev && is.st_ino == st.st_ino)
      throw std::invalid_argument(path + ": the output would overwrite the input " + in);
  }
}

void write_file_atomically(const std::string& path, const std::string& contents,
                           const std::vector<std::string>& inputs) {
  check_output_path(path, inputs);
  std::string tmp;
  const int fd = make_temp(path, &tmp);
  for (size_t done = 0; done < contents.size();) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      errno = e;
      fail_io(path, "write failed");
    }
    done += size_t(n);
  }
  finish(fd, tmp, path);
}

StagedFile::StagedFile(const std::string& target) : target_(target) {
  check_output_path(target);
  ::close(make_temp(target, &tmp_));
}

StagedFile::~StagedFile() {
  if (!done_) ::unlink(tmp_.c_str());
}

std::string StagedFile::name() const {
  return fs::path(tmp_).filename().string();
}

void StagedFile::commit() {
  const int fd = ::open(tmp_.c_str(), O_WRONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) fail_io(target_, "the temporary file " + tmp_ + " has gone");
  finish(fd, tmp_, target_);
  done_ = true;
}

}  // namespace filtersynth::cli
