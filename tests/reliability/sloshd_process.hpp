#pragma once
// A sloshd child process for the reliability tests (tests/reliability): started on 127.0.0.1
// with --port 0 on a given data directory, its port read from its first stdout line, its stderr
// (the log) appended to a file; stopped by whatever signal the test chooses (SIGTERM for a
// graceful stop, SIGKILL for a crash) and always reaped.

#include <fcntl.h>
#include <httplib.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace slosh::reliability {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A new empty directory under the system's temporary directory, named prefix-XXXXXX.
inline fs::path make_temp_dir(const std::string& prefix) {
  std::string pattern = (fs::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

/// The whole content of a file, empty when it cannot be read.
inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// One field of /proc/PID/status in KiB ("VmRSS", "VmHWM"); -1 when it cannot be read.
inline long proc_status_kib(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(field + ":", 0) != 0) continue;
    return std::stol(line.substr(field.size() + 1));
  }
  return -1;
}

/// A running sloshd. The constructor returns once it listens (or throws with its log); the
/// destructor kills (SIGKILL) and reaps it if the test has not stopped it.
class SloshdProcess {
 public:
  SloshdProcess(const std::string& sloshd, const fs::path& data_dir,
                const std::vector<std::string>& extra_args, fs::path log)
      : log_(std::move(log)) {
    std::vector<std::string> args = {sloshd, "--host",     "127.0.0.1",      "--port",
                                     "0",    "--data-dir", data_dir.string()};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // the SLOSH_* variables sloshd reads must not leak in from the environment
    std::vector<std::string> env_strings;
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

}  // namespace slosh::reliability
