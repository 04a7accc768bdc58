// The latency of status requests while slow clients hold connections to sloshd, on loopback: a
// real sloshd on a fresh data directory with one finished job, then N slow connections (256 by
// default) that each send half a request's headers and then one byte a second, never finishing
// them; while all of them are open, a client from 127.0.0.1 asks GET /v1/jobs/{id} over and over
// (a new connection each time) and the latencies are printed (median, p99, max), beside the same
// without slow connections. Two spreads of the slow connections: each from a loopback address of
// its own (127.0.1.x; all are within their share, so the server must hold every one), and all
// from one address (that address gets --max-connections-per-client of them, the others are
// refused at once). Then it waits for the server to cut them and prints when it did.
//
// With --check it fails (exit status 1) unless every status request was answered 200 in less
// than header_timeout / 2, every slow connection the server kept was still open when the
// measurement ended, and each was cut within header_timeout + 1.2 s of opening. The bound: the
// requests are all sent within header_timeout / 2 of the slow connections' opening, and one that
// found no thread to serve it would wait until a slow connection is cut, header_timeout after it
// opened, so at least header_timeout / 2; the 1.2 s is the server's 0.2 s check interval and a
// second for a busy machine.
//
//   slosh_slow_clients --sloshd PATH [--slow 256] [--header-timeout S] [--requests 200]
//                      [--interval-ms 10] [--spread both|own|one] [--check] [--report FILE]
//
// Without --header-timeout sloshd runs on its default (10 s), which the bounds then assume.
// Exit status 0 passed (or no --check), 1 failed, 2 usage.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/clients.hpp"
#include "support/sloshd_process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using slosh::test_support::client_address;
using slosh::test_support::Clock;
using slosh::test_support::closed_by_server;
using slosh::test_support::connect_from;
using slosh::test_support::SloshdProcess;

constexpr double kDefaultHeaderTimeout = 10.0;  // s, sloshd's default --header-timeout
constexpr double kCutSlack = 1.2;               // s, see the header comment

struct Options {
  std::string sloshd;
  int slow = 256;
  double header_timeout = 0.0;  // 0: sloshd's default, not passed
  int requests = 200;
  int interval_ms = 10;
  std::string spread = "both";
  bool check = false;
  std::string report;
};

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const std::size_t k =
      std::min(sorted.size() - 1, std::size_t(std::ceil(p * double(sorted.size())) - 1));
  return sorted[k];
}

json latency_summary(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return {{"count", ms.size()},
          {"p50", percentile(ms, 0.50)},
          {"p99", percentile(ms, 0.99)},
          {"max", ms.empty() ? 0.0 : ms.back()}};
}

std::string latency_text(const json& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "over %d requests: median %.1f ms, p99 %.1f ms, max %.1f ms",
                s["count"].get<int>(), s["p50"].get<double>(), s["p99"].get<double>(),
                s["max"].get<double>());
  return buf;
}

// GET /v1/jobs/{id} from 127.0.0.1, requests times (fewer if until passes first), interval_ms
// apart: the latencies in ms; a failure for each answer that is not 200.
std::vector<double> status_latencies(const Options& o, int port, const std::string& id,
                                     double timeout_s, Clock::time_point until,
                                     std::vector<std::string>& failures) {
  std::vector<double> ms;
  for (int k = 0; k < o.requests && Clock::now() < until; ++k) {
    httplib::Client c("127.0.0.1", port);
    c.set_connection_timeout(std::time_t(timeout_s), 0);
    c.set_read_timeout(std::time_t(timeout_s), 0);
    const Clock::time_point start = Clock::now();
    const auto r = c.Get("/v1/jobs/" + id);
    ms.push_back(1000.0 * since(start));
    if (!r || r->status != 200)
      failures.push_back("status request " + std::to_string(k) + ": " +
                         (r ? "HTTP " + std::to_string(r->status)
                            : "no answer (" + httplib::to_string(r.error()) + ")"));
    std::this_thread::sleep_for(std::chrono::milliseconds(o.interval_ms));
  }
  return ms;
}

// One spread of slow connections: opens them, measures, waits for the server to cut them.
json run_spread(const Options& o, int port, const std::string& id, double header_timeout,
                bool own_addresses, std::vector<std::string>& failures) {
  struct Slow {
    int fd = -1;
    Clock::time_point opened;
    double cut_after = -1.0;  // s after opening that the server closed it
    std::string seen;
  };
  std::vector<Slow> slow(std::size_t(o.slow));
  const std::string part = "GET /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ";
  for (int i = 0; i < o.slow; ++i) {
    Slow& s = slow[std::size_t(i)];
    s.fd = connect_from(client_address(own_addresses ? i : 0), port);
    s.opened = Clock::now();
    if (s.fd < 0) {
      failures.push_back("slow connection " + std::to_string(i) + " could not connect");
      continue;
    }
    ::send(s.fd, part.data(), part.size(), MSG_NOSIGNAL);
  }
  const Clock::time_point opened = slow.front().opened;

  // a byte a second on each open one, and the time the server closes each
  std::mutex mutex;
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    Clock::time_point next_byte = Clock::now() + std::chrono::seconds(1);
    while (!done) {
      const bool trickle = Clock::now() >= next_byte;
      if (trickle) next_byte += std::chrono::seconds(1);
      {
        std::lock_guard lock(mutex);
        for (Slow& s : slow) {
          if (s.fd < 0 || s.cut_after >= 0) continue;
          if (closed_by_server(s.fd, &s.seen)) {
            s.cut_after = since(s.opened);
          } else if (trickle) {
            ::send(s.fd, "a", 1, MSG_NOSIGNAL);
          }
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const auto count_open = [&] {
    std::lock_guard lock(mutex);
    return std::count_if(slow.begin(), slow.end(),
                         [](const Slow& s) { return s.fd >= 0 && s.cut_after < 0; });
  };

  // those over a limit are refused at once; the others stay
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const long kept = long(count_open());
  const auto until = opened + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(header_timeout / 2.0));
  const std::vector<double> ms =
      status_latencies(o, port, id, 3.0 * header_timeout, until, failures);
  const double measured_until = since(opened);
  const long open_after = long(count_open());
  const json latency = latency_summary(ms);

  // the server cuts the ones it kept
  const Clock::time_point wait_start = Clock::now();
  while (count_open() > 0 && since(wait_start) < header_timeout + 3.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  done = true;
  watcher.join();
  double first_cut = 1e9, last_cut = 0.0;
  long cut = 0, answered_408 = 0, answered_429 = 0, never_cut = 0;
  for (const Slow& s : slow) {
    if (s.fd >= 0) ::close(s.fd);
    if (s.fd < 0) continue;
    if (s.seen.rfind("HTTP/1.1 429 ", 0) == 0 && s.cut_after < 0.2 * header_timeout) {
      ++answered_429;
      continue;
    }
    if (s.cut_after < 0) {
      ++never_cut;
      continue;
    }
    ++cut;
    answered_408 += s.seen.rfind("HTTP/1.1 408 ", 0) == 0 ? 1 : 0;
    first_cut = std::min(first_cut, s.cut_after);
    last_cut = std::max(last_cut, s.cut_after);
  }

  const std::string what = std::to_string(o.slow) + " slow connections from " +
                           (own_addresses ? std::to_string(o.slow) + " addresses" : "one address");
  std::printf("%s: %ld kept, %ld refused at once (429)\n", what.c_str(), kept, answered_429);
  std::printf("  GET /v1/jobs/{id} while all %ld were open (the first %.1f s) %s\n", kept,
              measured_until, latency_text(latency).c_str());
  if (cut > 0)
    std::printf("  the kept ones cut %.2f-%.2f s after opening (%ld answered 408)%s\n", first_cut,
                last_cut, answered_408,
                never_cut > 0 ? (", " + std::to_string(never_cut) + " never").c_str() : "");
  else
    std::printf("  none of the kept ones was cut within %.0f s\n", header_timeout + 3.0);
  std::fflush(stdout);

  if (o.check) {
    const double bound_ms = 1000.0 * header_timeout / 2.0;
    if (ms.empty()) failures.push_back(what + ": no status request was measured");
    if (latency["max"].get<double>() >= bound_ms)
      failures.push_back(what + ": a status request took " +
                         std::to_string(latency["max"].get<double>()) + " ms, not under " +
                         std::to_string(bound_ms) + " ms (header_timeout / 2)");
    if (open_after != kept)
      failures.push_back(what + ": " + std::to_string(kept - open_after) +
                         " slow connections were cut during the measurement");
    if (never_cut > 0 || (cut > 0 && last_cut > header_timeout + kCutSlack))
      failures.push_back(what + ": slow connections not cut within header_timeout + " +
                         std::to_string(kCutSlack) + " s (" + std::to_string(never_cut) +
                         " never, the last after " + std::to_string(last_cut) + " s)");
  }
  return {{"slow", o.slow},
          {"addresses", own_addresses ? o.slow : 1},
          {"kept", kept},
          {"refused_429", answered_429},
          {"status_latency_ms", latency},
          {"measured_for_s", measured_until},
          {"cut_after_s", {{"first", cut > 0 ? first_cut : 0.0}, {"last", last_cut}}},
          {"answered_408", answered_408},
          {"never_cut", never_cut}};
}

int usage() {
  std::fprintf(stderr,
               "usage: slosh_slow_clients --sloshd PATH [--slow 256] [--header-timeout S]\n"
               "                          [--requests 200] [--interval-ms 10]\n"
               "                          [--spread both|own|one] [--check] [--report FILE]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--sloshd")
        o.sloshd = value();
      else if (a == "--slow")
        o.slow = std::stoi(value());
      else if (a == "--header-timeout")
        o.header_timeout = std::stod(value());
      else if (a == "--requests")
        o.requests = std::stoi(value());
      else if (a == "--interval-ms")
        o.interval_ms = std::stoi(value());
      else if (a == "--spread")
        o.spread = value();
      else if (a == "--check")
        o.check = true;
      else if (a == "--report")
        o.report = value();
      else
        return usage();
    } catch (const std::exception&) {
      return usage();
    }
  }
  if (o.sloshd.empty() || o.slow < 1 || o.requests < 1 ||
      (o.spread != "both" && o.spread != "own" && o.spread != "one"))
    return usage();
  const double header_timeout = o.header_timeout > 0.0 ? o.header_timeout : kDefaultHeaderTimeout;

  const fs::path root = slosh::test_support::make_temp_dir("sloshd-slow-clients");
  std::vector<std::string> failures;
  json report;
  {
    std::vector<std::string> args;
    if (o.header_timeout > 0.0) args = {"--header-timeout", std::to_string(o.header_timeout)};
    SloshdProcess server(o.sloshd, root / "var", args, root / "sloshd.log");
    std::printf(
        "sloshd %d on port %d, header timeout %g s; %d slow connections, each sending "
        "half its headers and then a byte a second\n",
        int(server.pid()), server.port(), header_timeout, o.slow);

    // one finished job, whose status is asked for
    httplib::Client c = server.client();
    const json job = {
        {"tank", {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}},
        {"excitation", {{"record", {{"synthetic", {{"duration", 0.2}, {"dt", 0.01}}}}}}},
        {"numerics", {{"particles_x", 12}}}};
    const auto posted = c.Post("/v1/jobs", job.dump(), "application/json");
    if (!posted || posted->status != 202) {
      std::fprintf(stderr, "FAIL: cannot submit the job\n");
      return 1;
    }
    const std::string id = json::parse(posted->body).at("id");
    for (int k = 0; k < 600; ++k) {
      const auto r = c.Get("/v1/jobs/" + id);
      if (r && r->status == 200 && json::parse(r->body).at("status") == "succeeded") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }

    const json baseline = latency_summary(
        status_latencies(o, server.port(), id, 30.0, Clock::time_point::max(), failures));
    std::printf("no slow connections: GET /v1/jobs/{id} %s\n", latency_text(baseline).c_str());
    report["header_timeout_s"] = header_timeout;
    report["baseline_status_latency_ms"] = baseline;
    if (o.spread != "one")
      report["own_addresses"] = run_spread(o, server.port(), id, header_timeout, true, failures);
    if (o.spread != "own")
      report["one_address"] = run_spread(o, server.port(), id, header_timeout, false, failures);
    const int status = server.stop(30.0);
    if (status != 0) failures.push_back("sloshd exited " + std::to_string(status) + " on SIGTERM");
  }
  report["failures"] = failures;
  if (!o.report.empty()) std::ofstream(o.report) << report.dump(2) << "\n";
  std::error_code ec;
  fs::remove_all(root, ec);
  for (const std::string& f : failures) std::fprintf(stderr, "FAIL: %s\n", f.c_str());
  if (o.check) std::printf("%s\n", failures.empty() ? "PASS" : "FAIL");
  return o.check && !failures.empty() ? 1 : 0;
}
