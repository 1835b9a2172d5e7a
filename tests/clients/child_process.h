// A child process for client tests: spawned with its stdout and stderr in files, waited
// for with a timeout, terminated (SIGTERM, then SIGKILL) when the test ends.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace quadmpc::testing {

class ChildProcess {
 public:
  /// Starts argv[0] with argv; stdout/stderr go to `output_file` (both) when given.
  ChildProcess(const std::vector<std::string>& argv, const std::string& output_file = "") {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!output_file.empty()) {
      posix_spawn_file_actions_addopen(&actions, 1, output_file.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    }
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    started_ = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) == 0;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~ChildProcess() { Terminate(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return started_; }
  pid_t pid() const { return pid_; }

  /// The exit code (128 + signal when killed), or nullopt when still running after timeout.
  std::optional<int> Wait(std::chrono::milliseconds timeout) {
    if (!started_) return std::nullopt;
    if (exit_code_) return exit_code_;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    do {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_code_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < deadline);
    return std::nullopt;
  }

  void Terminate() {
    if (!started_ || exit_code_) return;
    kill(pid_, SIGTERM);
    if (!Wait(std::chrono::milliseconds(3000))) {
      kill(pid_, SIGKILL);
      (void)Wait(std::chrono::milliseconds(3000));
    }
  }

 private:
  pid_t pid_ = 0;
  bool started_ = false;
  std::optional<int> exit_code_;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh directory under $TMPDIR (or /tmp) for one test's files.
inline std::string MakeTempDir(const std::string& tag) {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base && *base ? base : "/tmp") + "/quadmpc_" + tag + "_XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const char* dir = mkdtemp(buffer.data());
  return dir ? std::string(dir) : std::string();
}

}  // namespace quadmpc::testing
