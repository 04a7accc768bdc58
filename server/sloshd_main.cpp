// sloshd: the sloshing simulation service. Parses the configuration, starts the Service (which
// recovers the data directory), serves the v1 HTTP API until SIGINT or SIGTERM, then drains
// (new jobs are answered 503, running ones get --drain-seconds to finish) and stops the workers
// so that interrupted jobs are queued again for the next start.

#include <httplib.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "slosh/io/process.hpp"
#include "slosh/server/auth.hpp"
#include "slosh/server/config.hpp"
#include "slosh/server/http_server.hpp"
#include "slosh/server/routes.hpp"
#include "slosh/server/service.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // the data directory or the address cannot be used
constexpr int kExitUsage = 2;

void log_line(const std::string& line) {
  // one write per line, so lines from different threads do not interleave
  std::fprintf(stderr, "sloshd: %s\n", line.c_str());
}

// A graceful stop, while the HTTP server goes on answering: new jobs are refused (503), the
// running ones get up to `seconds` to finish (a second signal of `signals` ends the wait), then
// the service stops and the jobs still running are queued again for the next start.
void drain(slosh::server::Service& service, const sigset_t& signals, double seconds) {
  service.stop_accepting();
  const int running = service.health().running;
  if (running > 0 && seconds > 0.0)
    log_line("draining: waiting up to " + std::to_string(int(std::ceil(seconds))) + " s for " +
             std::to_string(running) + " running job(s)");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (service.health().running > 0 && std::chrono::steady_clock::now() < deadline) {
    const timespec poll_interval{0, 50'000'000};
    const int received = sigtimedwait(&signals, nullptr, &poll_interval);
    if (received == SIGINT || received == SIGTERM) {
      log_line("second signal: not waiting for the running jobs");
      break;
    }
  }
  service.shutdown();
}

// The slosh program for --executor slurm without --slosh: the one installed beside sloshd, or
// in the build tree's cli/ beside its server/, else slosh on the PATH.
std::string sibling_slosh() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "slosh";
  for (const std::filesystem::path& candidate :
       {self.parent_path() / "slosh", self.parent_path().parent_path() / "cli" / "slosh"})
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
  return "slosh";
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<slosh::server::ServerConfig> config;
  try {
    config = slosh::server::parse_config(std::vector<std::string>(argv + 1, argv + argc),
                                         [](const std::string& name) -> std::optional<std::string> {
                                           const char* value = std::getenv(name.c_str());
                                           return value ? std::optional<std::string>(value)
                                                        : std::nullopt;
                                         });
  } catch (const slosh::server::ConfigError& e) {
    std::fprintf(stderr, "sloshd: %s\n\n%s", e.what(), slosh::server::usage_text().c_str());
    return kExitUsage;
  }
  if (!config) {
    std::fputs(slosh::server::usage_text().c_str(), stdout);
    return kExitOk;
  }
  if (!config->token_file.empty()) {
    try {
      config->token = slosh::server::read_token_file(config->token_file);
    } catch (const slosh::server::TokenFileError& e) {
      std::fprintf(stderr, "sloshd: --token-file: %s\n", e.what());
      return kExitUsage;
    }
  }

  // SIGINT and SIGTERM are taken by one thread with sigwait; block them before any thread starts
  // so that none of the others receives them. SIGUSR1 wakes that thread when the server stops
  // by itself.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  signal(SIGPIPE, SIG_IGN);

  slosh::server::ServiceOptions options;
  options.data_dir = config->data_dir;
  options.workers = config->workers;
  options.queue_size = config->queue_size;
  options.limits = config->limits;
  if (config->executor == "slurm") {
    slosh::server::SlurmOptions slurm = config->slurm;
    slurm.limits = config->limits;
    if (!config->slurm_setup_file.empty()) {
      std::ifstream in(config->slurm_setup_file);
      std::ostringstream text;
      text << in.rdbuf();
      if (!in) {
        std::fprintf(stderr, "sloshd: --slurm-setup: cannot read %s\n",
                     config->slurm_setup_file.c_str());
        return kExitUsage;
      }
      slurm.setup = text.str();
    }
    if (slurm.slosh == "slosh") slurm.slosh = sibling_slosh();
    // Slurm's tools must answer before any job is taken, rather than every job failing later
    const slosh::io::CommandResult probe = slosh::io::run_command({"sbatch", "--version"});
    if (probe.status != 0) {
      std::string why = probe.err.empty() ? probe.out : probe.err;
      while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
      std::fprintf(stderr,
                   "sloshd: --executor slurm: sbatch --version failed (%s); is Slurm installed "
                   "and on PATH?\n",
                   why.empty() ? ("exit status " + std::to_string(probe.status)).c_str()
                               : why.c_str());
      return kExitFailure;
    }
    log_line("executor slurm: " + slurm.slosh + " run on the nodes" +
             (slurm.partition.empty() ? "" : ", partition " + slurm.partition) +
             (slurm.account.empty() ? "" : ", account " + slurm.account) +
             (slurm.time.empty() ? "" : ", time limit " + slurm.time));
    options.executor = std::make_shared<slosh::server::SlurmExecutor>(slurm, log_line);
  }
  slosh::server::Service service(options, log_line);
  try {
    service.start();
  } catch (const std::exception& e) {
    log_line(std::string("cannot use the data directory: ") + e.what());
    return kExitFailure;
  }

  // each open connection takes a file descriptor: the soft limit is raised to the hard one
  rlimit files{};
  if (::getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur < files.rlim_max) {
    files.rlim_cur = files.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &files);
    ::getrlimit(RLIMIT_NOFILE, &files);
  }
  constexpr rlim_t kFilesBesideConnections = 64;  // data files, the log, the listener
  if (files.rlim_cur != RLIM_INFINITY &&
      files.rlim_cur < rlim_t(config->connections.max_connections) + kFilesBesideConnections)
    log_line("warning: the limit of open files (" + std::to_string(files.rlim_cur) +
             ") is below --max-connections (" +
             std::to_string(config->connections.max_connections) + ") plus " +
             std::to_string(kFilesBesideConnections) + "; raise it (ulimit -n)");

  slosh::server::HttpServer http(config->connections, log_line);
  http.set_keep_alive_timeout(2);
  // httplib 0.11 listens with a backlog of 5, so a burst of new connections overflows it and the
  // kernel drops SYNs that clients resend only after a second; the listening socket is kept
  // here and its backlog raised once bound (listen() on a listening socket sets the backlog)
  socket_t listener = INVALID_SOCKET;
  http.set_socket_options([&listener](socket_t sock) {
    httplib::default_socket_options(sock);
    listener = sock;
  });
  slosh::server::install_routes(http, service, config->max_body_bytes, log_line, config->token);
  int port = config->port;
  if (port == 0) {
    port = http.bind_to_any_port(config->host);
  } else if (!http.bind_to_port(config->host, port)) {
    port = -1;
  }
  if (port <= 0) {
    log_line("cannot listen on " + config->host + ":" + std::to_string(config->port));
    service.shutdown();
    return kExitFailure;
  }
  if (listener != INVALID_SOCKET) ::listen(listener, SOMAXCONN);
  std::printf("sloshd: listening on http://%s:%d\n", config->host.c_str(), port);
  std::fflush(stdout);
  log_line(std::to_string(config->workers) + " workers, queue of " +
           std::to_string(config->queue_size) + ", data in " + config->data_dir);
  const slosh::server::ConnectionLimits& limits = config->connections;
  char connections[160];
  std::snprintf(connections, sizeof connections,
                "connections: at most %d, %d per client address; headers within %g s, bodies "
                "within %g s",
                limits.max_connections, limits.max_connections_per_client, limits.header_timeout,
                limits.body_timeout);
  log_line(connections);
  log_line(config->token.empty() ? "no token: every request is served (keep --host on loopback)"
                                 : "a bearer token is required on every request but GET /healthz");

  // stop() has no effect before listen_after_bind() runs, so it is repeated until it has
  std::atomic<bool> listening_done{false};
  std::atomic<bool> signalled{false};
  std::thread signal_thread([&] {
    int received = 0;
    sigwait(&signals, &received);
    if (received != SIGUSR1) {
      signalled = true;
      log_line(std::string("received ") + (received == SIGINT ? "SIGINT" : "SIGTERM") +
               ", stopping");
      drain(service, signals, config->drain_seconds);
    }
    while (!listening_done) {
      http.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });

  http.listen_after_bind();
  listening_done = true;
  pthread_kill(signal_thread.native_handle(), SIGUSR1);
  signal_thread.join();

  // after a signal drain() has stopped the service already; otherwise running jobs are
  // cancelled and marked queued again for the next start here
  service.shutdown();
  if (!signalled) {
    log_line("the server stopped listening unexpectedly");
    return kExitFailure;
  }
  log_line("stopped");
  return kExitOk;
}
