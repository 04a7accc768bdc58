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

constexpr const char* kFlags[] = {"--host",          "--port",         "--data-dir",
                                  "--workers",       "--queue-size",   "--max-body-bytes",
                                  "--max-particles", "--max-duration", "--max-record-points",
                                  "--max-steps",     "--token-file"};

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
         "              [--token-file PATH]\n"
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
         "\n"
         "Without a token anyone who can reach the port may use the API: keep the default\n"
         "--host 127.0.0.1 unless a token is set. The token is never logged.\n"
         "\n"
         "The first line on stdout is \"sloshd: listening on http://HOST:PORT\". SIGINT or\n"
         "SIGTERM stops the server; running jobs are queued again and finish after a restart.\n";
}

std::optional<ServerConfig> parse_config(
    const std::vector<std::string>& args,
    const std::function<std::optional<std::string>(const std::string&)>& getenv) {
  ServerConfig c;
  c.workers = default_workers();
  const std::pair<const char*, const char*> kEnv[] = {{"SLOSH_HOST", "--host"},
                                                      {"SLOSH_PORT", "--port"},
                                                      {"SLOSH_DATA_DIR", "--data-dir"},
                                                      {"SLOSH_WORKERS", "--workers"}};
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
  return c;
}

}  // namespace slosh::server
