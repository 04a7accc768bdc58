#include "slosh/server/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <thread>

namespace slosh::server {
namespace {

std::int64_t parse_integer(const std::string& flag, const std::string& text, std::int64_t lo,
                           std::int64_t hi) {
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty())
    throw ConfigError(flag + " must be an integer, got '" + text + "'");
  if (value < lo || value > hi)
    throw ConfigError(flag + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + text);
  return value;
}

double parse_positive(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) || value <= 0.0)
    throw ConfigError(flag + " must be a positive number, got '" + text + "'");
  return value;
}

constexpr double kMaxTimeout = 86400.0;           // s, a day: the longest header or body timeout
constexpr std::int64_t kMaxConnections = 100000;  // an open file each, and a thread

constexpr const char* kFlags[] = {"--host",          "--port",         "--data-dir",
                                  "--workers",       "--queue-size",   "--max-body-bytes",
                                  "--max-particles", "--max-duration", "--max-record-points",
                                  "--max-steps",     "--token-file",   "--drain-seconds",
                                  "--executor",      "--slurm-partition", "--slurm-account",
                                  "--slurm-time",    "--slurm-option", "--slurm-setup",
                                  "--slurm-poll",    "--slosh",        "--header-timeout",
                                  "--body-timeout",  "--max-connections",
                                  "--max-connections-per-client"};

bool is_flag(const std::string& name) {
  return std::find(std::begin(kFlags), std::end(kFlags), name) != std::end(kFlags);
}

// applies one setting, named by its flag, to the configuration
void apply(ServerConfig& c, const std::string& flag, const std::string& value) {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  if (flag == "--host") {
    if (value.empty()) throw ConfigError("--host must not be empty");
    c.host = value;
  } else if (flag == "--port") {
    c.port = int(parse_integer(flag, value, 0, 65535));
  } else if (flag == "--data-dir") {
    if (value.empty()) throw ConfigError("--data-dir must not be empty");
    c.data_dir = value;
  } else if (flag == "--workers") {
    c.workers = int(parse_integer(flag, value, 1, 1024));
  } else if (flag == "--queue-size") {
    c.queue_size = std::size_t(parse_integer(flag, value, 1, 1'000'000));
  } else if (flag == "--max-body-bytes") {
    c.max_body_bytes = std::size_t(parse_integer(flag, value, 1, kMax));
  } else if (flag == "--max-particles") {
    c.limits.max_particles = parse_integer(flag, value, 1, kMax);
  } else if (flag == "--max-duration") {
    c.limits.max_duration = parse_positive(flag, value);
  } else if (flag == "--max-record-points") {
    c.limits.max_record_points = std::size_t(parse_integer(flag, value, 2, kMax));
  } else if (flag == "--max-steps") {
    c.limits.max_steps = parse_integer(flag, value, 1, kMax);
  } else if (flag == "--token-file") {
    if (value.empty()) throw ConfigError("--token-file must not be empty");
    c.token_file = value;
  } else if (flag == "--executor") {
    if (value != "local" && value != "slurm")
      throw ConfigError("--executor must be local or slurm, got '" + value + "'");
    c.executor = value;
  } else if (flag == "--slurm-partition" || flag == "--slurm-account" ||
             flag == "--slurm-time") {
    // each becomes one #SBATCH line of the batch script
    if (value.find_first_of(" \t\n") != std::string::npos)
      throw ConfigError(flag + " must not hold spaces, got '" + value + "'");
    (flag == "--slurm-partition" ? c.slurm.partition
                                 : flag == "--slurm-account" ? c.slurm.account : c.slurm.time) =
        value;
  } else if (flag == "--slurm-option") {
    if (value.rfind("-", 0) != 0 || value.find('\n') != std::string::npos)
      throw ConfigError("--slurm-option must be one sbatch option such as --qos=short, got '" +
                        value + "'");
    c.slurm.sbatch_options.push_back(value);
  } else if (flag == "--slurm-setup") {
    if (value.empty()) throw ConfigError("--slurm-setup must not be empty");
    c.slurm_setup_file = value;
  } else if (flag == "--slurm-poll") {
    c.slurm.poll_seconds = parse_positive(flag, value);
  } else if (flag == "--slosh") {
    if (value.empty()) throw ConfigError("--slosh must not be empty");
    c.slurm.slosh = value;
  } else if (flag == "--header-timeout" || flag == "--body-timeout") {
    const double seconds = parse_positive(flag, value);
    if (seconds > kMaxTimeout)
      throw ConfigError(flag + " must be at most " + std::to_string(int(kMaxTimeout)) + " s, got " +
                        value);
    (flag == "--header-timeout" ? c.connections.header_timeout : c.connections.body_timeout) =
        seconds;
  } else if (flag == "--max-connections") {
    c.connections.max_connections = int(parse_integer(flag, value, 1, kMaxConnections));
  } else if (flag == "--max-connections-per-client") {
    c.connections.max_connections_per_client = int(parse_integer(flag, value, 1, kMaxConnections));
  } else if (flag == "--drain-seconds") {
    c.drain_seconds = value == "0" ? 0.0 : parse_positive(flag, value);
  } else {
    throw ConfigError("unknown option " + flag);
  }
}

}  // namespace

int default_workers() { return std::max(1, int(std::thread::hardware_concurrency() / 2)); }

std::string usage_text() {
  return "usage: sloshd [--host HOST] [--port PORT] [--data-dir DIR] [--workers N]\n"
         "              [--queue-size N] [--max-body-bytes N] [--max-particles N]\n"
         "              [--max-duration S] [--max-record-points N] [--max-steps N]\n"
         "              [--token-file PATH] [--drain-seconds S]\n"
         "              [--executor local|slurm] [--slurm-partition P] [--slurm-account A]\n"
         "              [--slurm-time T] [--slurm-option ARG]... [--slurm-setup FILE]\n"
         "              [--slurm-poll S] [--slosh PATH]\n"
         "              [--header-timeout S] [--body-timeout S] [--max-connections N]\n"
         "              [--max-connections-per-client N]\n"
         "\n"
         "The sloshing simulation service (HTTP API v1, see GET /v1/openapi.yaml).\n"
         "\n"
         "  --host HOST              address to listen on (127.0.0.1; env SLOSH_HOST)\n"
         "  --port PORT              port, 0 for any free one (8080; env SLOSH_PORT)\n"
         "  --data-dir DIR           records, jobs and results (./var; env SLOSH_DATA_DIR)\n"
         "  --workers N              jobs run at once (half the cores, at least 1;\n"
         "                           env SLOSH_WORKERS)\n"
         "  --queue-size N           jobs waiting, at most; more are answered 429 (64)\n"
         "  --max-body-bytes N       request body, at most; more is answered 413 (67108864)\n"
         "  --max-particles N        SPH particles per job (200000)\n"
         "  --max-duration S         simulated seconds per job (600)\n"
         "  --max-record-points N    samples per record (2000000)\n"
         "  --max-steps N            SPH time steps per job (50000000)\n"
         "  --token-file PATH        require \"Authorization: Bearer TOKEN\" on every request\n"
         "                           but GET /healthz, TOKEN being the first line of PATH\n"
         "                           (none; env SLOSH_TOKEN gives the token itself, and\n"
         "                           --token-file wins over it)\n"
         "  --drain-seconds S        on SIGINT or SIGTERM, answer new jobs 503 and wait up to\n"
         "                           S seconds for the running ones to finish (0)\n"
         "  --executor local|slurm   where jobs run (local; env SLOSH_EXECUTOR): local runs\n"
         "                           each in a worker thread; slurm hands each to Slurm with\n"
         "                           sbatch (one batch job running `slosh run`), follows it\n"
         "                           with squeue/sacct (pending = queued), cancels it with\n"
         "                           scancel and reads its results from the data directory,\n"
         "                           which must be on a filesystem the nodes share; --workers\n"
         "                           is then the number of jobs handed to Slurm at once\n"
         "  --slurm-partition P      sbatch --partition (the cluster's default)\n"
         "  --slurm-account A        sbatch --account (the user's default)\n"
         "  --slurm-time T           sbatch --time limit per job, e.g. 2:00:00 (the partition's)\n"
         "  --slurm-option ARG       one more #SBATCH line, e.g. --qos=short (repeatable)\n"
         "  --slurm-setup FILE       shell lines the batch script runs first (module loads)\n"
         "  --slurm-poll S           seconds between squeue calls per job (2)\n"
         "  --slosh PATH             the slosh program as the nodes see it (the slosh beside\n"
         "                           sloshd, else slosh on the PATH)\n"
         "  --header-timeout S       a request's line and headers must arrive within S seconds\n"
         "                           of its connection opening (or of the previous answer on\n"
         "                           it); else 408 and the connection is closed (10)\n"
         "  --body-timeout S         a request's body must arrive within S seconds of its\n"
         "                           headers; else 408 and the connection is closed (60)\n"
         "  --max-connections N      connections open at once; more are answered 503 (512)\n"
         "  --max-connections-per-client N\n"
         "                           connections open at once from one address; more are\n"
         "                           answered 429 (32; behind a reverse proxy every client has\n"
         "                           the proxy's address: raise it to --max-connections)\n"
         "\n"
         "Without a token anyone who can reach the port may use the API: keep the default\n"
         "--host 127.0.0.1 unless a token is set. The token is never logged.\n"
         "\n"
         "The first line on stdout is \"sloshd: listening on http://HOST:PORT\". SIGINT or\n"
         "SIGTERM stops the server: new jobs are answered 503, running jobs get\n"
         "--drain-seconds to finish, then those still running are queued again and finish\n"
         "after a restart. A second signal ends the wait.\n";
}

std::optional<ServerConfig> parse_config(
    const std::vector<std::string>& args,
    const std::function<std::optional<std::string>(const std::string&)>& getenv) {
  ServerConfig c;
  c.workers = default_workers();
  const std::pair<const char*, const char*> kEnv[] = {{"SLOSH_HOST", "--host"},
                                                      {"SLOSH_PORT", "--port"},
                                                      {"SLOSH_DATA_DIR", "--data-dir"},
                                                      {"SLOSH_WORKERS", "--workers"},
                                                      {"SLOSH_EXECUTOR", "--executor"}};
  for (const auto& [variable, flag] : kEnv) {
    if (const auto value = getenv(variable)) {
      try {
        apply(c, flag, *value);
      } catch (const ConfigError& e) {
        throw ConfigError(std::string(variable) + " (" + e.what() + ")");
      }
    }
  }
  if (const auto token = getenv("SLOSH_TOKEN")) c.token = *token;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i];
    if (flag == "-h" || flag == "--help") return std::nullopt;
    std::string value;
    const std::size_t eq = flag.find('=');
    if (flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    } else if (flag.rfind("--", 0) == 0) {
      if (!is_flag(flag)) throw ConfigError("unknown option " + flag);
      if (i + 1 >= args.size()) throw ConfigError(flag + " needs a value");
      value = args[++i];
    } else {
      throw ConfigError("unexpected argument '" + flag + "'");
    }
    if (!is_flag(flag)) throw ConfigError("unknown option " + flag);
    apply(c, flag, value);
  }
  if (c.connections.max_connections_per_client > c.connections.max_connections)
    throw ConfigError("--max-connections-per-client (" +
                      std::to_string(c.connections.max_connections_per_client) +
                      ") must not exceed --max-connections (" +
                      std::to_string(c.connections.max_connections) + ")");
  return c;
}

}  // namespace slosh::server
