#include "sweep_journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace filtersynth::cli {
namespace {

using nlohmann::json;

constexpr const char* kMagic = "filtersynth_sweep_journal";

void write_all(int fd, const std::string& text, const std::string& path) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(path + ": cannot append: " + std::strerror(errno));
    done += size_t(n);
  }
  if (::fdatasync(fd) != 0)
    throw std::runtime_error(path + ": fsync failed: " + std::strerror(errno));
}

void lock_or_throw(int fd, const std::string& path) {
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return;
  ::close(fd);
  throw std::runtime_error(path + ": in use by another running sweep (the journal is locked)");
}

std::string read_all(int fd, const std::string& path) {
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(path + ": cannot read: " + std::strerror(errno));
    if (n == 0) return text;
    text.append(buf, size_t(n));
  }
}

// A row as append() writes it: an object with an unsigned index; nullopt-like null otherwise.
json parse_row(std::string_view line) {
  const json j = json::parse(line, nullptr, false);
  if (!j.is_object() || !j.contains("index") || !j["index"].is_number_unsigned()) return json();
  return j;
}

}  // namespace

std::string SweepJournal::path_in(const std::string& dir) {
  return (std::filesystem::path(dir) / "journal.jsonl").string();
}

SweepJournal SweepJournal::create(const std::string& dir, const json& plan) {
  const std::string path = path_in(dir);
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd < 0 && errno == EEXIST)
    throw std::runtime_error(
        path + ": a sweep journal exists already; continue it with `filtersynth sweep --resume " +
        dir + "`, or remove it to start again");
  if (fd < 0) throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  lock_or_throw(fd, path);
  SweepJournal j(path, fd);
  j.plan_ = plan;
  write_all(fd, json{{kMagic, 1}, {"plan", plan}}.dump() + "\n", path);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
  return j;
}

SweepJournal SweepJournal::open(const std::string& dir) {
  const std::string path = path_in(dir);
  const int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0 && errno == ENOENT)
    throw std::invalid_argument(
        path + ": no sweep journal to resume (was the sweep started with --out " + dir + "?)");
  if (fd < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  lock_or_throw(fd, path);
  SweepJournal j(path, fd);
  const std::string text = read_all(fd, path);
  const size_t header_end = text.find('\n');
  const json header = header_end == std::string::npos
                          ? json()
                          : json::parse(text.substr(0, header_end), nullptr, false);
  if (!header.is_object() || !header.contains(kMagic) || header[kMagic] != 1 ||
      !header.contains("plan"))
    throw std::invalid_argument(path + ":1: a sweep journal header {\"" + std::string(kMagic) +
                                "\": 1, \"plan\": ...} expected");
  j.plan_ = header["plan"];
  size_t pos = header_end + 1, line = 1;
  while (pos < text.size()) {
    ++line;
    const size_t end = text.find('\n', pos);
    const bool torn = end == std::string::npos;
    const json row =
        parse_row(std::string_view(text).substr(pos, (torn ? text.size() : end) - pos));
    if (torn) {
      if (row.is_null()) {
        j.torn_bytes_ = text.size() - pos;
        if (::ftruncate(fd, off_t(pos)) != 0)
          throw std::runtime_error(path + ": cannot cut the torn last line");
      } else {
        write_all(fd, "\n", path);
      }
    } else if (row.is_null()) {
      throw std::invalid_argument(
          path + ":" + std::to_string(line) +
          ": a point row {\"index\": k, ...} expected (the journal is damaged)");
    }
    if (!row.is_null()) j.rows_.emplace(row["index"].get<size_t>(), row);
    pos = torn ? text.size() : end + 1;
  }
  return j;
}

SweepJournal::SweepJournal(SweepJournal&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(other.fd_),
      plan_(std::move(other.plan_)),
      rows_(std::move(other.rows_)),
      torn_bytes_(other.torn_bytes_) {
  other.fd_ = -1;
}

SweepJournal::~SweepJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void SweepJournal::check_indices(size_t points) const {
  if (!rows_.empty() && rows_.rbegin()->first >= points)
    throw std::invalid_argument(path_ + ": point " + std::to_string(rows_.rbegin()->first) +
                                " is outside the plan's " + std::to_string(points) +
                                " points (the journal is damaged)");
}

void SweepJournal::append(const std::vector<json>& rows) {
  std::string text;
  for (const json& row : rows) text += row.dump() + "\n";
  write_all(fd_, text, path_);
  for (const json& row : rows) rows_.emplace(row.at("index").get<size_t>(), row);
}

}  // namespace filtersynth::cli
