#pragma once
// The server's configuration: command-line flags, with environment variables as fallbacks.

#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/server/executor_slurm.hpp"
#include "slosh/server/http_server.hpp"

namespace slosh::server {

/// Everything sloshd can be told at start-up.
struct ServerConfig {
  std::string host = "127.0.0.1";
  int port = 8080;                                   // 0 = any free port
  std::string data_dir = "./var";                    // records, jobs and results live here
  int workers = 1;                                   // worker threads running jobs
  std::size_t queue_size = 64;                       // jobs waiting to run, at most
  std::size_t max_body_bytes = 64u * 1024u * 1024u;  // request body, at most (bytes)
  api::Limits limits;                                // job limits enforced by api::parse_job
  std::string token;       // from SLOSH_TOKEN; when not empty, requests need "Bearer <token>"
  std::string token_file;  // --token-file: read by sloshd at start-up, wins over token
  std::string executor = "local";  // --executor: "local" (worker threads) or "slurm"
  SlurmOptions slurm;              // --slurm-* and --slosh, for --executor slurm
  std::string slurm_setup_file;    // --slurm-setup: read by sloshd into slurm.setup
  double drain_seconds = 0.0;  // s that SIGINT/SIGTERM waits for running jobs before re-queueing
  // --header-timeout, --body-timeout, --max-connections, --max-connections-per-client
  ConnectionLimits connections;
};

/// A command line that cannot be used; what() says why.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The default number of worker threads: one per two hardware threads, at least one.
int default_workers();

/// The --help text.
std::string usage_text();

/// Reads the flags in args (without the program name) over the defaults; SLOSH_HOST, SLOSH_PORT,
/// SLOSH_DATA_DIR, SLOSH_WORKERS and SLOSH_EXECUTOR (looked up with getenv, which returns
/// nullopt when unset)
/// apply first, so a flag wins over its variable; SLOSH_TOKEN sets token. The --token-file is
/// only named here, not read. Returns nullopt when --help was asked for.
/// Throws ConfigError for an unknown flag, a missing value, a value out of range, or
/// --max-connections-per-client above --max-connections.
std::optional<ServerConfig> parse_config(
    const std::vector<std::string>& args,
    const std::function<std::optional<std::string>(const std::string&)>& getenv);

}  // namespace slosh::server
