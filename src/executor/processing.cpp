#include "executor/processing.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "core/text.hpp"
#include "sim/simulator.hpp"

extern char** environ;

namespace staygo::executor {

Status ReplayedProcessing::start(int poi, int hour, double, double start_s) {
  if (due_s_)
    return Error{ErrorCode::internal, "processing: the previous POI's result is still pending"};
  event_ = events_.event(poi, hour);
  due_s_ = start_s + proc_s_;
  return Ok{};
}

Expected<std::optional<ProcessingResult>> ReplayedProcessing::poll(double now_s) {
  if (!due_s_ || now_s < *due_s_) return std::optional<ProcessingResult>{};
  const ProcessingResult r{event_, *due_s_};
  due_s_.reset();
  return std::optional<ProcessingResult>{r};
}

Status CommandProcessing::start(int poi, int hour, double clock_s, double) {
  if (pid_ > 0)
    return Error{ErrorCode::internal, "processing: the previous POI's command is still running"};
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string_view s(*e);
    if (!s.starts_with("STAYGO_POI=") && !s.starts_with("STAYGO_HOUR=") &&
        !s.starts_with("STAYGO_CLOCK="))
      env_strings.emplace_back(s);
  }
  env_strings.push_back(fmt::format("STAYGO_POI={}", poi));
  env_strings.push_back(fmt::format("STAYGO_HOUR={}", hour));
  env_strings.push_back(fmt::format("STAYGO_CLOCK={}", format_clock(clock_s, 0)));
  std::vector<char*> envp;
  envp.reserve(env_strings.size() + 1);
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string sh = "/bin/sh", dash_c = "-c", cmd = command_;
  char* argv[] = {sh.data(), dash_c.data(), cmd.data(), nullptr};

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // The command's stdout must not mix with ours (--json): it goes to stderr.
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  // Its own process group, so that cancel() reaches whatever the shell started as well.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/bin/sh", &actions, &attributes, argv, envp.data());
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    return Error{ErrorCode::process_failed,
                 fmt::format("--process: cannot start /bin/sh: {}", std::strerror(rc))};
  pid_ = pid;
  poi_ = poi;
  return Ok{};
}

Expected<std::optional<ProcessingResult>> CommandProcessing::poll(double now_s) {
  if (pid_ <= 0) return std::optional<ProcessingResult>{};
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0) return std::optional<ProcessingResult>{};
  // The result is the shell's exit; anything it left running in its group goes with it.
  kill(-pid_, SIGKILL);
  pid_ = -1;
  if (r < 0)
    return Error{ErrorCode::process_failed,
                 fmt::format("--process: POI {}: waitpid: {}", poi_, std::strerror(errno))};
  if (WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 1))
    return std::optional<ProcessingResult>{ProcessingResult{WEXITSTATUS(status) == 1, now_s}};
  if (WIFEXITED(status))
    return Error{ErrorCode::process_failed,
                 fmt::format("--process: POI {}: exit status {} (0 = no event, 1 = event)", poi_,
                             WEXITSTATUS(status))};
  return Error{ErrorCode::process_failed,
               fmt::format("--process: POI {}: killed by signal {}", poi_, WTERMSIG(status))};
}

void CommandProcessing::cancel() {
  if (pid_ <= 0) return;
  // The whole group: SIGTERM, a moment to clean up, then SIGKILL (which cannot be ignored, so
  // the wait below always ends).
  kill(-pid_, SIGTERM);
  int status = 0;
  bool reaped = false;
  for (int i = 0; i < 50 && !reaped; ++i) {
    reaped = waitpid(pid_, &status, WNOHANG) == pid_;
    if (!reaped) usleep(10'000);
  }
  kill(-pid_, SIGKILL);
  while (!reaped) reaped = waitpid(pid_, &status, 0) == pid_ || errno != EINTR;
  pid_ = -1;
}

}  // namespace staygo::executor
