#include "tools/check/program_run.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>

extern char** environ;

namespace citymorph::check {

ProgramRun run_program(const std::vector<std::string>& argv, const std::string& output_file) {
  ProgramRun run;
  if (argv.empty()) return run;
  std::vector<std::string> copy = argv;
  std::vector<char*> args;
  for (std::string& a : copy) args.push_back(a.data());
  args.push_back(nullptr);

  const bool capture = output_file.empty();
  int pipe_ends[2] = {-1, -1};
  if (capture && ::pipe2(pipe_ends, O_CLOEXEC) != 0) return run;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (capture) {
    posix_spawn_file_actions_adddup2(&actions, pipe_ends[1], 1);
  } else {
    posix_spawn_file_actions_addopen(&actions, 1, output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  posix_spawn_file_actions_adddup2(&actions, 1, 2);

  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (capture) ::close(pipe_ends[1]);
  if (started != 0) {
    if (capture) ::close(pipe_ends[0]);
    return run;
  }
  if (capture) {
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(pipe_ends[0], buf, sizeof buf);
      if (n > 0) run.output.append(buf, static_cast<std::size_t>(n));
      else if (n == 0 || errno != EINTR) break;
    }
    ::close(pipe_ends[0]);
  }
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

ProgramRun run_shell(const std::string& command, const std::string& output_file) {
  return run_program({"/bin/sh", "-c", command}, output_file);
}

}  // namespace citymorph::check
