// A C++ client of the sloshd HTTP API (httplib::Client and nlohmann::json): uploads an earthquake
// record (or uses the service's synthetic record), submits a job for the seed paper's tank,
// polls it with its progress on stderr, downloads the JSON result and prints the peaks.
//
//   slosh_client_example [--url URL] [--record FILE] [--model sph|linear] [--particles-x N]
//                        [--end S] [--pga G] [--poll S]
//
// Exit status: 0 succeeded, 1 a request failed or the job failed, 2 usage, 3 diverged.

#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

namespace {

using nlohmann::json;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitDiverged = 3;

const char* kUsage =
    "usage: slosh_client_example [--url URL] [--record FILE] [--model sph|linear]\n"
    "                            [--particles-x N] [--end S] [--pga G] [--poll S]\n"
    "\n"
    "Runs the seed paper's tank (0.4 m x 0.4 m, 0.1 m of water) on a sloshd server.\n"
    "\n"
    "  --url URL         the server (default: $SLOSH_URL or http://127.0.0.1:8080)\n"
    "  --record FILE     a PEER AT2 or CSV record to upload; without it the job uses the\n"
    "                    service's deterministic synthetic record, peak --pga\n"
    "  --model M         sph (default) or linear\n"
    "  --particles-x N   SPH particles across the tank (default 30; the paper: 60)\n"
    "  --end S           simulate 0..S s of the record (default 2.5)\n"
    "  --pga G           scale the record to this peak, g (default 0.2457, the paper's)\n"
    "  --poll S          s between polls (default 0.5)\n";

struct Options {
  std::string url;
  std::string record;  // empty: the synthetic record
  std::string model = "sph";
  int particles_x = 30;
  double end = 2.5;     // s
  double pga = 0.2457;  // g
  double poll = 0.5;    // s
};

// A request that did not get the expected answer; what() says why, with the server's error.
class RequestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

double positive_number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v > 0.0))
    throw std::invalid_argument(flag + " takes a positive number, got '" + text + "'");
  return v;
}

// The options of the command line; nullopt for --help. Throws std::invalid_argument.
std::optional<Options> parse_options(int argc, char** argv) {
  Options o;
  const char* env_url = std::getenv("SLOSH_URL");
  o.url = env_url && *env_url ? env_url : "http://127.0.0.1:8080";
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "-h" || flag == "--help") return std::nullopt;
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value (or is unknown)");
    const std::string value = argv[++i];
    if (flag == "--url") {
      o.url = value;
    } else if (flag == "--record") {
      o.record = value;
    } else if (flag == "--model") {
      if (value != "sph" && value != "linear")
        throw std::invalid_argument("--model is sph or linear, got '" + value + "'");
      o.model = value;
    } else if (flag == "--particles-x") {
      o.particles_x = int(positive_number(flag, value));
    } else if (flag == "--end") {
      o.end = positive_number(flag, value);
    } else if (flag == "--pga") {
      o.pga = positive_number(flag, value);
    } else if (flag == "--poll") {
      o.poll = positive_number(flag, value);
    } else {
      throw std::invalid_argument("unknown option " + flag);
    }
  }
  while (!o.url.empty() && o.url.back() == '/') o.url.pop_back();
  return o;
}

// "HTTP 422 invalid_field (field tank.fill_height): <message>" from an error answer.
std::string describe_error(const httplib::Result& r) {
  if (!r) return "no answer (" + httplib::to_string(r.error()) + ")";
  std::string text = "HTTP " + std::to_string(r->status);
  const json body = json::parse(r->body, nullptr, false);
  if (body.is_object() && body.contains("error") && body["error"].is_object()) {
    const json& e = body["error"];
    text += " " + e.value("code", std::string());
    if (e.contains("field") && e["field"].is_string())
      text += " (field " + e["field"].get<std::string>() + ")";
    text += ": " + e.value("message", std::string());
  } else {
    text += ": " + r->body.substr(0, 300);
  }
  return text;
}

// The JSON body of an answer with the expected status; anything else throws RequestError.
json expect(const httplib::Result& r, int status, const std::string& what) {
  if (!r || r->status != status) throw RequestError(what + ": " + describe_error(r));
  return json::parse(r->body);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RequestError("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The job document: the paper's tank and gauges under the given record.
json make_job(const Options& o, const json& record) {
  json excitation = {{"record", record}, {"start", 0.0}, {"end", o.end}};
  if (!record.contains("synthetic")) excitation["scale_to_pga"] = o.pga;
  json job = {{"model", o.model},
              {"tank", {{"length", 0.4}, {"breadth", 0.3}, {"height", 0.4}, {"fill_height", 0.1}}},
              {"excitation", excitation},
              {"output",
               {{"interval", 0.01},
                {"probes", {{{"name", "left"}, {"x", 0.01}}, {{"name", "right"}, {"x", 0.39}}}}}}};
  if (o.model == "sph") job["numerics"] = {{"preset", "paper"}, {"particles_x", o.particles_x}};
  return job;
}

// POST /v1/jobs, waiting out a full queue (429) for as long as Retry-After says.
std::string submit(httplib::Client& client, const std::string& url, const json& job) {
  for (;;) {
    const httplib::Result r = client.Post("/v1/jobs", job.dump(), "application/json");
    if (r && r->status == 429) {
      const int delay = std::max(1, std::atoi(r->get_header_value("Retry-After").c_str()));
      std::fprintf(stderr, "the queue is full; retrying in %d s\n", delay);
      std::this_thread::sleep_for(std::chrono::seconds(delay));
      continue;
    }
    return expect(r, 202, "POST " + url + "/v1/jobs").at("id").get<std::string>();
  }
}

// Polls the job until it has finished, printing its progress; returns the last job document.
json wait_for(httplib::Client& client, const std::string& url, const std::string& id, double poll) {
  std::string last;
  for (;;) {
    const json job = expect(client.Get("/v1/jobs/" + id), 200, "GET " + url + "/v1/jobs/" + id);
    const std::string status = job.at("status");
    char line[160];
    if (status == "running") {
      std::snprintf(line, sizeof line, "running %5.1f %%, t = %.2f s, %.0f steps/s, ETA %.0f s",
                    100.0 * job.value("progress", 0.0), job.value("sim_time", 0.0),
                    job.value("steps_per_second", 0.0), job.value("eta_seconds", 0.0));
    } else {
      std::snprintf(line, sizeof line, "%s", status.c_str());
    }
    if (line != last) std::fprintf(stderr, "job %s: %s\n", id.c_str(), line);
    last = line;
    if (status != "queued" && status != "running") return job;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll));
  }
}

void print_peaks(const json& result) {
  std::printf("status %s, model %s, %g s simulated\n",
              result.at("status").get<std::string>().c_str(),
              result.at("model").get<std::string>().c_str(), result.value("end_time", 0.0));
  for (const auto& [name, p] : result.at("peaks").at("probes").items()) {
    // a non-finite peak is null in JSON
    const auto num = [](const json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
    std::printf("  probe %-8s max %+.4f m at %.2f s, min %+.4f m at %.2f s\n", name.c_str(),
                num(p["max"]), num(p["t_max"]), num(p["min"]), num(p["t_min"]));
  }
  const json& force = result.at("peaks").at("force");
  if (force["max_abs"].is_number())
    std::printf("  max |force| %.2f N/m at %.2f s\n", force["max_abs"].get<double>(),
                force["t"].get<double>());
  const json& d = result.at("diagnostics");
  if (d.contains("steps"))
    std::printf("  %lld steps in %.2f s of wall time\n", d["steps"].get<long long>(),
                d.value("wall_seconds", 0.0));
}

int run(const Options& o) {
  httplib::Client client(o.url);
  client.set_connection_timeout(5, 0);
  client.set_read_timeout(60, 0);

  // the record: uploaded once (multipart "file" part, its name becomes the record's), then used
  // by id; or the service's synthetic motion
  json record;
  if (!o.record.empty()) {
    const std::string name = std::filesystem::path(o.record).filename().string();
    const json meta = expect(
        client.Post("/v1/records", httplib::MultipartFormDataItems{{"file", read_file(o.record),
                                                                    name, "text/plain"}}),
        201, "POST " + o.url + "/v1/records");
    std::fprintf(stderr, "record %s: %s, %d samples, PGA %.4f g\n",
                 meta.at("id").get<std::string>().c_str(),
                 meta.at("name").get<std::string>().c_str(), meta.at("npts").get<int>(),
                 meta.at("pga_g").get<double>());
    record = {{"id", meta.at("id")}};
  } else {
    record = {{"synthetic", {{"duration", o.end}, {"dt", 0.01}, {"pga_g", o.pga}, {"seed", 1}}}};
  }

  const std::string id = submit(client, o.url, make_job(o, record));
  std::fprintf(stderr, "job %s queued\n", id.c_str());
  const json job = wait_for(client, o.url, id, o.poll);
  const std::string status = job.at("status");
  if (status == "failed" || status == "cancelled") {
    const json why =
        job.value("error", json()).is_string() ? job["error"] : job.value("reason", json());
    std::fprintf(stderr, "job %s %s: %s\n", id.c_str(), status.c_str(),
                 why.is_string() ? why.get<std::string>().c_str() : "");
    return kExitFailure;
  }

  // the result document, every 10th sample of the series (the peaks are of the whole run)
  const json result = expect(client.Get("/v1/jobs/" + id + "/result?every=10"), 200,
                             "GET " + o.url + "/v1/jobs/" + id + "/result");
  print_peaks(result);
  if (status == "diverged") {
    std::fprintf(stderr, "job %s diverged: %s\n", id.c_str(),
                 result.value("reason", json()).dump().c_str());
    return kExitDiverged;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<Options> options;
  try {
    options = parse_options(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "slosh_client_example: %s\n\n%s", e.what(), kUsage);
    return kExitUsage;
  }
  if (!options) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  try {
    return run(*options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh_client_example: %s\n", e.what());
    return kExitFailure;
  }
}
