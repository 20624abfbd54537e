#include "sweep_point_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

extern char** environ;

namespace filtersynth::cli {
namespace {

using nlohmann::json;

constexpr size_t kReasonLength = 300;

// The number at `path` in j, or null when it is absent, null or not a number.
json number_at(const json& j, const std::vector<std::string>& path) {
  const json* q = &j;
  for (const auto& key : path) {
    if (!q->is_object() || !q->contains(key)) return nullptr;
    q = &(*q)[key];
  }
  return q->is_number() ? *q : json(nullptr);
}

std::string last_log_line(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

std::string ended_how(int wait_status) {
  if (WIFSIGNALED(wait_status))
    return "killed by signal " + std::to_string(WTERMSIG(wait_status)) + " (" +
           strsignal(WTERMSIG(wait_status)) + ")";
  if (WIFEXITED(wait_status)) return "exit status " + std::to_string(WEXITSTATUS(wait_status));
  return "ended abnormally";
}

json read_result(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  const json r = json::parse(in, nullptr, false);
  return r.is_object() ? r : json(nullptr);
}

std::string clip(std::string s) {
  if (s.size() > kReasonLength) s = s.substr(0, kReasonLength) + "...";
  return s;
}

}  // namespace

json task_to_json(const PointTask& t) {
  return {{"index", t.index}, {"args", t.args}, {"json", t.json_path}};
}

PointTask task_from_json(const json& j) {
  try {
    return {j.at("index").get<size_t>(), j.at("args").get<std::vector<std::string>>(),
            j.at("json").get<std::string>()};
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("sweep: malformed task message: ") + e.what());
  }
}

std::string child_executable() {
  if (const char* env = std::getenv("FILTERSYNTH_SWEEP_CHILD"); env && *env) return env;
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0)
    throw std::runtime_error("sweep: cannot find the filtersynth executable (/proc/self/exe)");
  buf[n] = '\0';
  return buf;
}

json point_row(const PointTask& task, int wait_status, double wall_seconds) {
  const int code = WIFEXITED(wait_status)
                       ? WEXITSTATUS(wait_status)
                       : 128 + (WIFSIGNALED(wait_status) ? WTERMSIG(wait_status) : 0);
  const json r = read_result(task.json_path);
  json row = {{"index", task.index}, {"exit_code", code}};
  const bool have = r.is_object();
  std::string status = have && r.contains("status") && r["status"].is_string()
                           ? r["status"].get<std::string>()
                       : code == 2 ? "invalid-input"
                                   : "no-result";
  std::string reason = have && r.contains("message") && r["message"].is_string()
                           ? r["message"].get<std::string>()
                           : "";
  if (!have) {
    reason = last_log_line(task.json_path + ".log");
    const std::string how = ended_how(wait_status);
    reason = reason.empty() ? "no result JSON; " + how : reason + " (" + how + ")";
  }
  const bool usable =
      have && r.contains("usable") && r["usable"].is_boolean() && r["usable"].get<bool>();
  const json* cert = have && r.contains("certificates") && r["certificates"].is_object()
                         ? &r["certificates"]
                         : nullptr;
  const bool cert_passed = cert && cert->contains("passed") && (*cert)["passed"].is_boolean() &&
                           (*cert)["passed"].get<bool>();
  row.update({{"status", status},
              {"usable", usable},
              {"gamma", number_at(r, {"gamma"})},
              {"objective", number_at(r, {"objective"})},
              {"certificates_passed", cert_passed},
              {"hinf_squared", number_at(r, {"certificates", "hinf", "squared"})},
              {"gain_norm", number_at(r, {"certificates", "gain_norm"})},
              {"slowest_pole", number_at(r, {"certificates", "closed_loop", "slowest_pole"})},
              {"seconds", number_at(r, {"seconds"})},
              {"wall_seconds", wall_seconds},
              {"reason", clip(reason)}});
  return row;
}

ChildPool::ChildPool(std::string exe, int jobs) : exe_(std::move(exe)) {
  for (char** e = environ; *e; ++e) env_.emplace_back(*e);
  if (jobs <= 1) return;
  for (const char* name : {"OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"})
    if (!std::getenv(name)) env_.push_back(std::string(name) + "=1");
}

void ChildPool::start(const PointTask& task) {
  std::error_code ec;
  std::filesystem::remove(task.json_path, ec);
  const std::string log = task.json_path + ".log";
  std::filesystem::remove(log, ec);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW,
                                   0666);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> argv{const_cast<char*>(exe_.c_str())};
  for (const auto& a : task.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  std::vector<char*> envp;
  for (auto& e : env_) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int err = posix_spawn(&pid, exe_.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (err == 0) {
    running_[pid] = {task, std::chrono::steady_clock::now()};
    return;
  }
  json row = point_row(task, 127 << 8, 0.0);
  row["reason"] = "cannot start " + exe_ + ": " + std::strerror(err);
  failed_.push_back(row);
}

json ChildPool::wait_one() {
  if (!failed_.empty()) {
    json row = failed_.back();
    failed_.pop_back();
    return row;
  }
  for (;;) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0 && errno == EINTR) return nullptr;
    if (pid < 0)
      throw std::runtime_error(std::string("sweep: waiting for a point's child failed: ") +
                               std::strerror(errno));
    const auto it = running_.find(pid);
    if (it == running_.end()) continue;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.started)
            .count();
    json row = point_row(it->second.task, status, wall);
    running_.erase(it);
    return row;
  }
}

void ChildPool::signal_all(int signal) const {
  for (const auto& [pid, r] : running_) ::kill(pid, signal);
}

}  // namespace filtersynth::cli
