// A bounded load test of sloshd on loopback: a real sloshd on a fresh data directory, N client
// threads (each connecting from a loopback address of its own, 127.0.1.x, as distinct clients
// do) that each submit a short SPH job, poll its status until it ends, fetch its result and
// start over, for a given time; a 429 (full queue) is honoured by waiting its Retry-After. Then
// the clients stop submitting, the jobs in flight finish, and the run is checked:
//
//   - no 5xx, no transport error, no unexpected status, every 429 with a Retry-After in [1, 60];
//   - sloshd did not crash and exits 0 on SIGTERM;
//   - the job list holds exactly the accepted jobs (a refused submission left nothing), all
//     succeeded, each with its result files on disk;
//   - every accepted job ran exactly once: one "running" and one "succeeded" line in the log per
//     job, no "interrupted", and each client saw its job's status move forward only
//     (queued -> running -> succeeded, never back).
//
// It prints requests/s, status-endpoint latency percentiles, the count of 429s and the server's
// resident memory (VmRSS, VmHWM) at the end. Exit status 0 passed, 1 failed, 2 usage.
//
//   slosh_load_test --sloshd PATH [--duration 60] [--clients 200] [--workers 1]
//                   [--queue-size 64] [--poll-ms 100] [--particles-x 12] [--end 0.2]
//                   [--keep-alive] [--report FILE.json]

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/clients.hpp"
#include "support/sloshd_process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using slosh::test_support::Clock;
using slosh::test_support::SloshdProcess;

struct Options {
  std::string sloshd;
  double duration = 60.0;  // s of submitting
  int clients = 200;
  int workers = 1;
  int queue_size = 64;
  int poll_ms = 100;           // ms between status polls of one client
  int particles_x = 12;        // the short job's resolution
  double end = 0.2;            // s simulated by the short job
  bool keep_alive = false;     // one connection per client instead of one per request
  double drain_limit = 120.0;  // s the jobs in flight may take to finish after the load
  std::string report;
};

// What one client thread saw.
struct ClientStats {
  long requests = 0;
  long load_requests = 0;  // sent while the load lasted
  long accepted = 0;
  long refused_429 = 0;
  long bad_retry_after = 0;
  std::vector<double> status_ms;  // latency of GET /v1/jobs/{id}
  std::vector<std::string> ids;   // accepted jobs
  std::vector<std::string> failures;
};

std::string rank_name(int rank) {
  static const char* kNames[] = {"queued", "running", "succeeded"};
  return rank >= 0 && rank < 3 ? kNames[rank] : "?";
}

int status_rank(const std::string& status) {
  if (status == "queued") return 0;
  if (status == "running") return 1;
  if (status == "succeeded") return 2;
  return -1;  // failed, diverged, cancelled: not expected of these jobs
}

json short_job(const Options& o, int seed) {
  return {{"tank", {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}},
          {"excitation",
           {{"record",
             {{"synthetic", {{"duration", o.end}, {"dt", 0.01}, {"pga_g", 0.2}, {"seed", seed}}}}},
            {"end", o.end}}},
          {"numerics", {{"particles_x", o.particles_x}}},
          {"output", {{"interval", 0.02}}}};
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const std::size_t k =
      std::min(sorted.size() - 1, std::size_t(std::ceil(p * double(sorted.size())) - 1));
  return sorted[k];
}

// One client: submit, poll to the end, fetch the result, again, until stop_at; then it waits for
// the job it has in flight (polling) until drain_until.
void client_loop(const Options& o, int port, int index, Clock::time_point stop_at,
                 Clock::time_point drain_until, ClientStats& st) {
  httplib::Client c("127.0.0.1", port);
  // from an address of its own, as distinct clients are (sloshd limits connections per address)
  c.set_socket_options(slosh::test_support::bind_to(slosh::test_support::client_address(index)));
  c.set_keep_alive(o.keep_alive);
  c.set_connection_timeout(10, 0);
  c.set_read_timeout(30, 0);
  std::mt19937 rng(std::uint32_t(index) * 7919u + 1u);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  const std::string body = short_job(o, index).dump();

  const auto fail = [&](const std::string& what) {
    if (st.failures.size() < 20)
      st.failures.push_back("client " + std::to_string(index) + ": " + what);
  };
  // every answer: counted, and anything but the expected codes is a failure
  const auto check = [&](const httplib::Result& r, const std::string& what,
                         std::initializer_list<int> ok) -> bool {
    ++st.requests;
    if (Clock::now() < stop_at) ++st.load_requests;
    if (!r) {
      fail(what + ": no answer (" + httplib::to_string(r.error()) + ")");
      return false;
    }
    if (std::find(ok.begin(), ok.end(), r->status) == ok.end()) {
      fail(what + ": HTTP " + std::to_string(r->status) + " " + r->body.substr(0, 200));
      return false;
    }
    return true;
  };

  // spread the start over the first second, as clients do not arrive all at once
  std::this_thread::sleep_for(std::chrono::duration<double>(jitter(rng)));
  while (Clock::now() < stop_at) {
    const auto posted = c.Post("/v1/jobs", body, "application/json");
    if (!check(posted, "POST /v1/jobs", {202, 429})) return;
    if (posted->status == 429) {
      ++st.refused_429;
      // Retry-After is honoured, with up to 50 % jitter so that the clients do not come back
      // in step
      int wait_s = 0;
      try {
        wait_s = std::stoi(posted->get_header_value("Retry-After"));
      } catch (const std::exception&) {
      }
      if (wait_s < 1 || wait_s > 60) {
        ++st.bad_retry_after;
        wait_s = 1;
      }
      std::this_thread::sleep_for(
          std::chrono::duration<double>(wait_s * (1.0 + 0.5 * jitter(rng))));
      continue;
    }
    const std::string id = json::parse(posted->body).at("id").get<std::string>();
    ++st.accepted;
    st.ids.push_back(id);

    // poll until it ends; its status may only move forward
    int rank = 0;
    while (rank < 2) {
      if (Clock::now() > drain_until) {
        fail("job " + id + " still " + rank_name(rank) + " at the end of the drain");
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(o.poll_ms));
      const auto t0 = Clock::now();
      const auto r = c.Get("/v1/jobs/" + id);
      st.status_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      if (!check(r, "GET /v1/jobs/" + id, {200})) return;
      const std::string status = json::parse(r->body).at("status").get<std::string>();
      const int now = status_rank(status);
      if (now < 0) {
        fail("job " + id + " ended " + status + ": " + r->body.substr(0, 300));
        return;
      }
      if (now < rank) {
        fail("job " + id + " went back from " + rank_name(rank) + " to " + status);
        return;
      }
      rank = now;
    }
    const auto result = c.Get("/v1/jobs/" + id + "/result?every=5");
    if (!check(result, "GET /v1/jobs/" + id + "/result", {200})) return;
    if (json::parse(result->body).value("status", "") != "succeeded")
      fail("job " + id + ": the result's status is not succeeded");
  }
}

// "job <id> <word>" lines of the log, counted per id and word
std::map<std::string, std::map<std::string, int>> job_events(const std::string& log) {
  static const std::string kPrefix = "sloshd: job ";
  constexpr std::size_t kIdLength = 32;
  std::map<std::string, std::map<std::string, int>> events;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(kPrefix, 0) != 0 || line.size() < kPrefix.size() + kIdLength + 2) continue;
    const std::string id = line.substr(kPrefix.size(), kIdLength);
    const std::size_t word = kPrefix.size() + kIdLength + 1;
    const std::size_t end = line.find_first_of(" :", word);
    ++events[id][line.substr(word, end == std::string::npos ? std::string::npos : end - word)];
  }
  return events;
}

int usage(const char* message) {
  std::fprintf(stderr,
               "slosh_load_test: %s\nusage: slosh_load_test --sloshd PATH [--duration S] "
               "[--clients N] [--workers N] [--queue-size N] [--poll-ms MS] [--particles-x N] "
               "[--end S] [--keep-alive] [--report FILE]\n",
               message);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--sloshd")
        o.sloshd = value();
      else if (a == "--duration")
        o.duration = std::stod(value());
      else if (a == "--clients")
        o.clients = std::stoi(value());
      else if (a == "--workers")
        o.workers = std::stoi(value());
      else if (a == "--queue-size")
        o.queue_size = std::stoi(value());
      else if (a == "--poll-ms")
        o.poll_ms = std::stoi(value());
      else if (a == "--particles-x")
        o.particles_x = std::stoi(value());
      else if (a == "--end")
        o.end = std::stod(value());
      else if (a == "--keep-alive")
        o.keep_alive = true;
      else if (a == "--report")
        o.report = value();
      else
        throw std::invalid_argument("unknown option " + a);
    }
  } catch (const std::exception& e) {
    return usage(e.what());
  }
  if (o.sloshd.empty()) return usage("--sloshd is required");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines appear as they are printed
  if (!(o.duration > 0.0) || o.clients < 1 || o.workers < 1 || o.queue_size < 1 || o.poll_ms < 1)
    return usage("durations and counts must be positive");

  const fs::path root = slosh::test_support::make_temp_dir("slosh-load");
  const fs::path data = root / "var";
  std::vector<std::string> failures;
  json report;
  {
    std::optional<SloshdProcess> server;
    try {
      server.emplace(o.sloshd, data,
                     std::vector<std::string>{"--workers", std::to_string(o.workers),
                                              "--queue-size", std::to_string(o.queue_size)},
                     root / "sloshd.log");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "FAIL: %s\n", e.what());
      return 1;
    }
    std::printf(
        "sloshd %d on port %d: %d clients for %.0f s, %d worker(s), queue of %d, "
        "jobs of %d particles across and %.2f s simulated, poll every %d ms%s\n",
        int(server->pid()), server->port(), o.clients, o.duration, o.workers, o.queue_size,
        o.particles_x, o.end, o.poll_ms, o.keep_alive ? ", keep-alive" : "");
    std::fflush(stdout);

    // ---- the load
    const auto start = Clock::now();
    const auto stop_at = start + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(o.duration));
    const auto drain_until = stop_at + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(o.drain_limit));
    std::vector<ClientStats> stats(std::size_t(o.clients));
    std::vector<std::thread> threads;
    for (int i = 0; i < o.clients; ++i)
      threads.emplace_back(client_loop, std::cref(o), server->port(), i, stop_at, drain_until,
                           std::ref(stats[std::size_t(i)]));
    for (std::thread& t : threads) t.join();
    const double drained_s = std::chrono::duration<double>(Clock::now() - stop_at).count();

    ClientStats all;
    for (ClientStats& s : stats) {
      all.requests += s.requests;
      all.load_requests += s.load_requests;
      all.accepted += s.accepted;
      all.refused_429 += s.refused_429;
      all.bad_retry_after += s.bad_retry_after;
      all.status_ms.insert(all.status_ms.end(), s.status_ms.begin(), s.status_ms.end());
      all.ids.insert(all.ids.end(), s.ids.begin(), s.ids.end());
      for (const std::string& f : s.failures) failures.push_back(f);
    }
    std::sort(all.status_ms.begin(), all.status_ms.end());
    if (all.bad_retry_after > 0)
      failures.push_back(std::to_string(all.bad_retry_after) +
                         " answers 429 without a Retry-After in [1, 60]");
    if (all.accepted == 0) failures.push_back("no job was accepted");

    // ---- the server after the load
    const long rss_kib = slosh::test_support::proc_status_kib(server->pid(), "VmRSS");
    const long hwm_kib = slosh::test_support::proc_status_kib(server->pid(), "VmHWM");
    const std::set<std::string> accepted(all.ids.begin(), all.ids.end());
    if (accepted.size() != all.ids.size()) failures.push_back("an id was handed out twice");
    if (!server->alive()) {
      failures.push_back("sloshd is not running after the load");
    } else {
      httplib::Client c = server->client();
      const auto health = c.Get("/healthz");
      if (!health || health->status != 200)
        failures.push_back("GET /healthz failed after the load");
      const auto list = c.Get("/v1/jobs");
      if (!list || list->status != 200) {
        failures.push_back("GET /v1/jobs failed after the load");
      } else {
        std::set<std::string> listed;
        const json document = json::parse(list->body);
        for (const json& j : document.at("jobs")) {
          const std::string id = j.at("id").get<std::string>();
          listed.insert(id);
          if (j.at("status") != "succeeded")
            failures.push_back("job " + id + " is listed " + j.at("status").get<std::string>());
        }
        if (listed != accepted)
          failures.push_back("the job list has " + std::to_string(listed.size()) +
                             " jobs, the clients had " + std::to_string(accepted.size()) +
                             " accepted");
      }
    }
    const int stop_status = [&] {
      server->signal(SIGTERM);
      return server->wait(30.0);
    }();
    if (stop_status != 0)
      failures.push_back("sloshd exited with status " + std::to_string(stop_status) +
                         " on SIGTERM (expected 0)");

    // exactly once: the log's events per job, and the files on disk
    const auto events = job_events(slosh::test_support::read_file(server->log()));
    std::size_t job_dirs = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(data / "jobs"))
      if (e.is_directory()) ++job_dirs;
    if (job_dirs != accepted.size())
      failures.push_back(std::to_string(job_dirs) + " job directories for " +
                         std::to_string(accepted.size()) + " accepted jobs");
    long checked = 0;
    for (const std::string& id : accepted) {
      const auto it = events.find(id);
      const std::map<std::string, int> none;
      const std::map<std::string, int>& ev = it == events.end() ? none : it->second;
      const auto count = [&](const char* word) {
        const auto w = ev.find(word);
        return w == ev.end() ? 0 : w->second;
      };
      if (count("queued") != 1 || count("running") != 1 || count("succeeded") != 1 ||
          ev.size() != 3) {
        std::string seen;
        for (const auto& [word, n] : ev) seen += " " + word + " x" + std::to_string(n);
        failures.push_back("job " + id + " log events:" + (seen.empty() ? " none" : seen));
        continue;
      }
      const fs::path dir = data / "jobs" / id;
      try {
        const json status = json::parse(slosh::test_support::read_file(dir / "status.json"));
        const json result = json::parse(slosh::test_support::read_file(dir / "result.json"));
        if (status.at("status") != "succeeded" || result.at("status") != "succeeded" ||
            !fs::exists(dir / "result.csv") || !fs::exists(dir / "result.h5"))
          throw std::runtime_error("not succeeded with all its result files");
        ++checked;
      } catch (const std::exception& e) {
        failures.push_back("job " + id + " on disk: " + e.what());
      }
    }
    for (const auto& [id, ev] : events)
      if (!accepted.count(id)) failures.push_back("the log has job " + id + ", never accepted");

    const double rps = double(all.load_requests) / o.duration;
    std::printf(
        "requests: %ld during the load (%.0f/s), %ld in all; jobs accepted %ld "
        "(%.1f/s), 429 answers %ld; drain after the load %.1f s\n",
        all.load_requests, rps, all.requests, all.accepted, double(all.accepted) / o.duration,
        all.refused_429, drained_s);
    std::printf(
        "GET /v1/jobs/{id} latency over %zu requests: p50 %.1f ms, p95 %.1f ms, "
        "p99 %.1f ms, max %.1f ms\n",
        all.status_ms.size(), percentile(all.status_ms, 0.50), percentile(all.status_ms, 0.95),
        percentile(all.status_ms, 0.99), all.status_ms.empty() ? 0.0 : all.status_ms.back());
    std::printf(
        "sloshd at the end: VmRSS %.1f MiB, VmHWM %.1f MiB; SIGTERM exit status %d; "
        "%ld jobs checked ran exactly once\n",
        double(rss_kib) / 1024.0, double(hwm_kib) / 1024.0, stop_status, checked);
    report = {{"clients", o.clients},
              {"duration_s", o.duration},
              {"workers", o.workers},
              {"queue_size", o.queue_size},
              {"poll_ms", o.poll_ms},
              {"keep_alive", o.keep_alive},
              {"requests_during_load", all.load_requests},
              {"requests_per_second", rps},
              {"requests_total", all.requests},
              {"jobs_accepted", all.accepted},
              {"answers_429", all.refused_429},
              {"status_latency_ms",
               {{"count", all.status_ms.size()},
                {"p50", percentile(all.status_ms, 0.50)},
                {"p95", percentile(all.status_ms, 0.95)},
                {"p99", percentile(all.status_ms, 0.99)},
                {"max", all.status_ms.empty() ? 0.0 : all.status_ms.back()}}},
              {"drain_s", drained_s},
              {"vm_rss_kib", rss_kib},
              {"vm_hwm_kib", hwm_kib},
              {"exit_status", stop_status},
              {"jobs_checked_once", checked},
              {"failures", failures}};
    if (!failures.empty()) {
      std::fprintf(stderr, "---- sloshd log (last lines)\n");
      const std::string log = slosh::test_support::read_file(server->log());
      std::fprintf(stderr, "%s\n", log.substr(log.size() > 4000 ? log.size() - 4000 : 0).c_str());
    }
  }
  if (!o.report.empty()) {
    std::ofstream out(o.report);
    out << report.dump(2) << "\n";
  }
  std::error_code ec;
  fs::remove_all(root, ec);
  for (const std::string& f : failures) std::fprintf(stderr, "FAIL: %s\n", f.c_str());
  if (!failures.empty()) return 1;
  std::printf("PASS\n");
  return 0;
}
