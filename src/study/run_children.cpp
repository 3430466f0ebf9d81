// SPDX-License-Identifier: GPL-3.0-or-later
// Child processes under limits: fork, setrlimit, exec; the parent enforces the wall clock with
// SIGKILL and collects each child's peak memory from wait4. Between fork and exec the child
// calls only async-signal-safe functions (the argv arrays are built before forking).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>

#include "core/error.h"
#include "study/study.h"

namespace hatch3d::study {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t job;
  Clock::time_point start;
  bool killed = false;
};

[[noreturn]] void exec_child(char* const* argv, const char* stderr_path, const ChildLimits& limits) {
  setpgid(0, 0);  // a group of its own: the timeout kills what it starts too (python3 for gcoder)
  const int null = open("/dev/null", O_RDWR);
  if (null >= 0) {
    dup2(null, STDIN_FILENO);
    dup2(null, STDOUT_FILENO);
  }
  const int err = open(stderr_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (err >= 0) dup2(err, STDERR_FILENO);
  rlimit core{0, 0};
  setrlimit(RLIMIT_CORE, &core);
  const rlim_t cpu = static_cast<rlim_t>(std::ceil(limits.timeout_s)) + 1;
  rlimit cpu_limit{cpu, cpu + 1};
  setrlimit(RLIMIT_CPU, &cpu_limit);
  if (limits.memory_mb > 0) {
    const rlim_t bytes = static_cast<rlim_t>(limits.memory_mb) << 20;
    rlimit as{bytes, bytes};
    setrlimit(RLIMIT_AS, &as);
  }
  execv(argv[0], argv);
  _exit(127);
}

}  // namespace

std::vector<ChildOutcome> run_children(const std::vector<ChildJob>& jobs, const ChildLimits& limits,
                                       const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<ChildOutcome> out(jobs.size());
  // Every argv as char* arrays, before any fork.
  std::vector<std::vector<char*>> argvs(jobs.size());
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    for (const auto& a : jobs[j].argv) argvs[j].push_back(const_cast<char*>(a.c_str()));
    argvs[j].push_back(nullptr);
  }
  const std::size_t at_once = std::max<std::size_t>(1, limits.jobs);
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limits.timeout_s));
  std::map<pid_t, Running> running;
  std::size_t next = 0, done = 0;
  while (done < jobs.size()) {
    while (next < jobs.size() && running.size() < at_once) {
      const pid_t pid = fork();
      if (pid < 0) {
        for (const auto& [p, r] : running) kill(-p, SIGKILL), kill(p, SIGKILL);
        for (const auto& [p, r] : running) waitpid(p, nullptr, 0);
        throw InputError("--jobs", std::string("cannot start a child process: ") + std::strerror(errno));
      }
      if (pid == 0) exec_child(argvs[next].data(), jobs[next].stderr_path.c_str(), limits);
      setpgid(pid, pid);  // also here, so the group exists before any kill (either call may lose the race)
      running[pid] = {next, Clock::now()};
      ++next;
    }
    int status = 0;
    rusage usage{};
    const pid_t pid = wait4(-1, &status, WNOHANG, &usage);
    if (pid > 0) {
      const auto it = running.find(pid);
      if (it == running.end()) continue;  // not one of ours
      kill(-pid, SIGKILL);  // what the child left running in its group
      ChildOutcome& o = out[it->second.job];
      o.exited = WIFEXITED(status);
      o.exit_code = o.exited ? WEXITSTATUS(status) : 0;
      o.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      o.timed_out = it->second.killed;
      o.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // kB on Linux
      o.wall_s = std::chrono::duration<double>(Clock::now() - it->second.start).count();
      running.erase(it);
      ++done;
      if (progress) progress(done, jobs.size());
      continue;
    }
    if (pid < 0 && errno != EINTR && errno != ECHILD) throw InputError("--jobs", std::string("wait4: ") + std::strerror(errno));
    const auto now = Clock::now();
    for (auto& [p, r] : running) {
      if (!r.killed && now - r.start > timeout) {
        kill(-p, SIGKILL);
        kill(p, SIGKILL);
        r.killed = true;
      }
    }
    timespec pause{0, 2000000};  // 2 ms
    nanosleep(&pause, nullptr);
  }
  return out;
}

}  // namespace hatch3d::study
