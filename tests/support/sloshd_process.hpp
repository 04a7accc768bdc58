#pragma once
// A sloshd child process for the tests that drive the real server (tests/server,
// tests/reliability): started on 127.0.0.1 with --port 0 on a given data directory, its port read
// from its first stdout line, its stderr (the log) appended to a file; stopped by whatever signal
// the test chooses (SIGTERM for a graceful stop, SIGKILL for a crash) and always reaped.

#include <fcntl.h>
#include <httplib.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/files.hpp"

extern char** environ;

namespace slosh::test_support {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// One field of /proc/PID/status in KiB ("VmRSS", "VmHWM"); -1 when it cannot be read.
inline long proc_status_kib(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(field + ":", 0) != 0) continue;
    return std::stol(line.substr(field.size() + 1));
  }
  return -1;
}

/// A running sloshd. The constructor starts the binary sloshd on data_dir with extra_args after
/// the host, port and data directory, in this process's environment without its SLOSH_* variables
/// plus extra_env ("NAME=value", which wins), and returns once it listens (or throws with its
/// log). The destructor kills (SIGKILL) and reaps it if the test has not stopped it.
class SloshdProcess {
 public:
  SloshdProcess(const std::string& sloshd, const fs::path& data_dir,
                const std::vector<std::string>& extra_args, fs::path log,
                const std::vector<std::string>& extra_env = {})
      : log_(std::move(log)) {
    std::vector<std::string> args = {sloshd, "--host",     "127.0.0.1",      "--port",
                                     "0",    "--data-dir", data_dir.string()};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // the SLOSH_* variables sloshd reads must not leak in from the environment
    std::vector<std::string> env_strings(extra_env);
    for (char** e = environ; *e; ++e)
      if (std::string(*e).rfind("SLOSH_", 0) != 0) env_strings.push_back(*e);
    std::vector<char*> envp;
    for (std::string& e : env_strings) envp.push_back(e.data());
    envp.push_back(nullptr);

    int out[2];
    if (pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int rc = posix_spawn(&pid_, sloshd.c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    if (rc != 0) {
      close(out[0]);
      pid_ = -1;
      throw std::runtime_error("cannot start " + sloshd);
    }
    out_ = out[0];

    // "sloshd: listening on http://127.0.0.1:PORT" is the first line
    std::string line;
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (line.empty() || line.back() != '\n') {
      pollfd p{out_, POLLIN, 0};
      if (Clock::now() > deadline || poll(&p, 1, 100) < 0) break;
      if (!(p.revents & (POLLIN | POLLHUP))) continue;
      char c;
      if (read(out_, &c, 1) != 1) break;
      line.push_back(c);
    }
    static const std::regex kListening(R"(sloshd: listening on http://127\.0\.0\.1:(\d+)\n)");
    std::smatch m;
    if (!std::regex_match(line, m, kListening)) {
      kill_now();
      throw std::runtime_error("sloshd did not start: '" + line + "'; log:\n" + read_file(log_));
    }
    port_ = std::stoi(m[1]);
  }
  ~SloshdProcess() { kill_now(); }
  SloshdProcess(const SloshdProcess&) = delete;
  SloshdProcess& operator=(const SloshdProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  const fs::path& log() const { return log_; }

  /// A client of this server (no keep-alive, as httplib's default), read timeout in seconds.
  httplib::Client client(int read_timeout_s = 30) const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(read_timeout_s, 0);
    c.set_connection_timeout(5, 0);
    return c;
  }

  /// True while the process has not exited (it is reaped here if it has).
  bool alive() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == 0) return true;
    reaped(status);
    return false;
  }

  void signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }

  /// Waits for the process to exit: its exit status, 128 + the signal that ended it, or -1 when
  /// it was still running after timeout_s (it is then killed).
  int wait(double timeout_s) {
    if (pid_ <= 0) return exit_status_;
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        reaped(status);
        exit_status_ = -1;
        return exit_status_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    reaped(status);
    return exit_status_;
  }

  /// SIGTERM, then waits (SIGKILL after timeout_s): a graceful stop; the status as wait() gives it.
  int stop(double timeout_s = 30.0) {
    signal(SIGTERM);
    return wait(timeout_s);
  }

  /// SIGKILL and reap: a crash at this very moment.
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped(status);
  }

 private:
  void reaped(int status) {
    pid_ = -1;
    if (out_ >= 0) close(out_);
    out_ = -1;
    exit_status_ = WIFEXITED(status)     ? WEXITSTATUS(status)
                   : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                         : -1;
  }

  fs::path log_;
  pid_t pid_ = -1;
  int out_ = -1;
  int port_ = 0;
  int exit_status_ = -1;
};

}  // namespace slosh::test_support
