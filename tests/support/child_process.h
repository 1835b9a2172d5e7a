// A child process for the loopback tests: started with posix_spawn, its stdout and
// stderr written to a file, the environment passed in explicitly, stopped (SIGTERM,
// then SIGKILL) when the object goes away.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace quadmpc::testing {

/// The current environment without the variables named in `drop`, plus `add` ("K=V").
inline std::vector<std::string> EnvironmentWith(const std::vector<std::string>& add,
                                                const std::vector<std::string>& drop) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string key = entry.substr(0, entry.find('='));
    bool dropped = false;
    for (const std::string& d : drop) dropped = dropped || key == d;
    for (const std::string& a : add) dropped = dropped || key == a.substr(0, a.find('='));
    if (!dropped) env.push_back(entry);
  }
  env.insert(env.end(), add.begin(), add.end());
  return env;
}

class ChildProcess {
 public:
  /// Starts argv[0] with `argv`; stdout and stderr go to `output_file` (truncated).
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env,
               const std::string& output_file)
      : output_file_(output_file) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<char*> envp;
    for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    started_ = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), envp.data()) == 0;
    posix_spawn_file_actions_destroy(&actions);
    running_ = started_;
  }
  ~ChildProcess() { Stop(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return started_; }
  pid_t pid() const { return pid_; }

  /// True once the process has ended; its exit code (or 128 + signal) in exit_code().
  bool Exited() {
    if (!running_) return started_;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      running_ = false;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return !running_;
  }
  int exit_code() const { return exit_code_; }

  /// SIGTERM, up to 5 s to end, then SIGKILL.
  void Stop() {
    if (!running_) return;
    kill(pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!Exited() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (running_) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      running_ = false;
      exit_code_ = 128 + SIGKILL;
    }
  }

  /// Everything the process has written so far.
  std::string Output() const {
    std::ifstream in(output_file_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  std::string output_file_;
  pid_t pid_ = 0;
  bool started_ = false;
  bool running_ = false;
  int exit_code_ = -1;
};

}  // namespace quadmpc::testing
