#include "mvs/sfm/subprocess.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "engine/core/errors.h"

extern char** environ;

namespace semrec {
namespace {

// Closes both ends of a pipe when it leaves scope.
struct Pipe {
  int fd[2] = {-1, -1};
  ~Pipe() {
    for (int f : fd)
      if (f >= 0) close(f);
  }
  void Close(int i) {
    if (fd[i] >= 0) close(fd[i]);
    fd[i] = -1;
  }
};

}  // namespace

std::string ProcessResult::LastLines(std::size_t n) const {
  std::vector<std::string> picked;
  for (auto it = tail.rbegin(); it != tail.rend() && picked.size() < n; ++it) {
    if (it->find_first_not_of(" \t") != std::string::npos) picked.push_back(*it);
  }
  std::string out;
  for (auto it = picked.rbegin(); it != picked.rend(); ++it) {
    if (!out.empty()) out += " | ";
    out += *it;
  }
  return out;
}

ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::function<void(const std::string& line)>& on_line,
                         std::size_t keep_lines) {
  if (argv.empty()) throw ValueError("RunProcess: empty argument list");
  Pipe out;
  if (pipe2(out.fd, O_CLOEXEC) != 0)
    throw Error(fmt::format("cannot create a pipe for '{}': {}", argv[0], std::strerror(errno)));

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out.fd[1], 1);
  posix_spawn_file_actions_adddup2(&actions, out.fd[1], 2);

  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  ProcessResult result;
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    result.exit_code = 127;
    result.start_error = fmt::format("cannot run '{}': {}", argv[0], std::strerror(rc));
    return result;
  }
  out.Close(1);  // only the child writes; EOF arrives when it exits

  auto emit = [&](std::string& line) {
    if (on_line) on_line(line);
    result.tail.push_back(line);
    while (result.tail.size() > keep_lines) result.tail.pop_front();
    line.clear();
  };
  std::string line;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(out.fd[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    for (ssize_t i = 0; i < n; ++i) {
      if (buffer[i] == '\n' || buffer[i] == '\r') {
        if (!line.empty()) emit(line);  // blank lines (and "\r\n" pairs) carry nothing
      } else {
        line.push_back(buffer[i]);
      }
    }
  }
  if (!line.empty()) emit(line);

  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error(fmt::format("waiting for '{}' failed: {}", argv[0], std::strerror(errno)));
  }
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.exit_code = 128 + WTERMSIG(status);
  } else {
    result.exit_code = 1;
  }
  // posix_spawnp reports a missing program through exit status 127 of the child.
  if (result.exit_code == 127 && result.tail.empty())
    result.start_error = fmt::format("cannot run '{}': program not found or not executable", argv[0]);
  return result;
}

}  // namespace semrec
