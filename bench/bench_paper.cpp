// Benchmark of the engine on the paper case (seed section 3.3: 0.4 m tank, 0.1 m of water,
// El Centro scaled to 0.2457 g) for each numerics preset, run through the `slosh` command of
// this build and, with --baseline, of another build (scripts/build_baseline.sh COMMIT builds
// one), in the same run: repeats interleaved build by build, medians reported. Prints figures;
// asserts nothing (timing is not a test).
//
//   bench_paper [--record RECORD.AT2] [--duration S] [--repeat N] [--threads N[,N...]]
//               [--presets paper,fast,accurate] [--baseline PATH/TO/slosh] [--slosh PATH]
//
// Per preset, build and thread count: steps, median wall time of the run (the result's
// wall_seconds: settling included, start-up and writing excluded), us per step, kernel
// evaluations per second (pairs closer than h per step, as this build counts them, times steps
// per second; the same count is used for the baseline, whose own output does not have it),
// the ratio of the baseline's wall time to this build's at the same thread count (x_faster)
// and the ratio of the build's own wall time on the first thread count of the list to this one
// (x_threads). Every build and thread count runs once per repeat, in turn. Before and after the
// runs it prints the round trip of one cache line between two threads (median of five rounds
// of 200 000 hand-offs): what a two-thread step pays at each of its hand-offs and for each
// record the other thread wrote, which on this project's virtual machine moved between about
// 100 and 400 ns from hour to hour; and before the runs the core's clock (core_clock_ghz).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core_clock.hpp"
#include "slosh/io/process.hpp"

namespace {

using nlohmann::json;

struct Sample {
  double wall = 0.0;  // s
  std::int64_t steps = 0;
  double pairs_per_step = 0.0;
  std::string status;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// One `slosh run` of the preset's job; exits the benchmark with the reason when it fails.
Sample run_once(const std::string& slosh, const std::string& job_path, const std::string& out_path,
                int threads) {
  const slosh::io::CommandResult r = slosh::io::run_command(
      {slosh, "run", job_path, "--json", out_path, "--threads", std::to_string(threads), "--quiet"});
  if (r.status != 0) {
    std::fprintf(stderr, "bench_paper: %s run %s ended with status %d: %s\n", slosh.c_str(),
                 job_path.c_str(), r.status, r.err.c_str());
    std::exit(1);
  }
  std::ifstream in(out_path);
  const json result = json::parse(in);
  Sample s;
  const json& d = result.at("diagnostics");
  s.wall = d.at("wall_seconds").get<double>();
  s.steps = d.at("steps").get<std::int64_t>();
  s.pairs_per_step = d.contains("pairs_per_step") ? d.at("pairs_per_step").get<double>() : 0.0;
  s.status = result.at("status").get<std::string>();
  return s;
}

using slosh::bench::core_clock_ghz;

// The round trip of one cache line between two threads, ns: one thread writes an odd number,
// the other answers with the next even one; median of five rounds of 200 000.
double cache_line_round_trip() {
  alignas(64) static std::atomic<int> flag{0};
  constexpr int kRounds = 200000;
  std::vector<double> ns;
  for (int round = 0; round < 5; ++round) {
    flag.store(0);
    std::thread answer([] {
      for (int i = 0; i < kRounds; ++i) {
        while (flag.load(std::memory_order_acquire) != 2 * i + 1) {
        }
        flag.store(2 * i + 2, std::memory_order_release);
      }
    });
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kRounds; ++i) {
      flag.store(2 * i + 1, std::memory_order_release);
      while (flag.load(std::memory_order_acquire) != 2 * i + 2) {
      }
    }
    const auto t1 = std::chrono::steady_clock::now();
    answer.join();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / kRounds);
  }
  std::sort(ns.begin(), ns.end());
  return ns[2];
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  // the default record: the project's reference data, in ../shared beside the project
  std::string record = std::string(SLOSH_SHARED_DIR) + "/data/ground_motions/I-ELC180.AT2";
  std::string baseline, slosh = SLOSH_CLI_PATH;
  std::vector<std::string> presets = {"paper", "fast", "accurate"};
  double duration = 40.0;
  int repeat = 3;
  std::vector<int> thread_counts = {1};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_paper: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--record") record = value();
    else if (a == "--duration") duration = std::atof(value().c_str());
    else if (a == "--repeat") repeat = std::max(1, std::atoi(value().c_str()));
    else if (a == "--threads") {
      thread_counts.clear();
      for (const std::string& t : split(value())) thread_counts.push_back(std::max(1, std::atoi(t.c_str())));
      if (thread_counts.empty()) thread_counts = {1};
    }
    else if (a == "--presets") presets = split(value());
    else if (a == "--baseline") baseline = value();
    else if (a == "--slosh") slosh = value();
    else {
      std::fprintf(stderr,
                   "usage: bench_paper [--record RECORD.AT2] [--duration S] [--repeat N] [--threads N[,N...]]\n"
                   "                   [--presets paper,fast,accurate] [--baseline SLOSH] [--slosh SLOSH]\n");
      return 2;
    }
  }
  // the job documents live in a temporary folder, and relative record paths in a job are read
  // from the job's folder: pass the record's absolute path
  if (char* absolute = realpath(record.c_str(), nullptr)) {
    record = absolute;
    std::free(absolute);
  } else {
    std::fprintf(stderr, "bench_paper: cannot read %s\n", record.c_str());
    return 1;
  }
  char dir_template[] = "/tmp/bench_paper.XXXXXX";
  const char* dir = mkdtemp(dir_template);
  if (!dir) {
    std::perror("bench_paper: mkdtemp");
    return 1;
  }
  struct Build {
    std::string name, slosh;
  };
  std::vector<Build> builds = {{"this", slosh}};
  if (!baseline.empty()) builds.push_back({"baseline", baseline});

  std::map<std::string, std::string> jobs;  // preset -> job document path
  for (const std::string& preset : presets) {
    const json job = {
        {"tank", {{"length", 0.4}, {"breadth", 0.3}, {"height", 0.4}, {"fill_height", 0.1}}},
        {"excitation", {{"record", {{"path", record}}}, {"scale_to_pga", 0.2457}, {"start", 0.0},
                        {"end", duration}}},
        {"numerics", {{"preset", preset}}},
        {"output", {{"interval", 0.01},
                    {"probes", json::array({{{"name", "left"}, {"x", 0.01}},
                                            {{"name", "right"}, {"x", 0.39}}})}}}};
    const std::string path = std::string(dir) + "/" + preset + ".json";
    std::ofstream(path) << job.dump(2);
    jobs[preset] = path;
  }

  std::string counts;
  for (int t : thread_counts) counts += (counts.empty() ? "" : ",") + std::to_string(t);
  std::printf("# paper case, %s scaled to 0.2457 g, %.3g s, thread(s) %s, %d interleaved repeat(s)\n",
              record.c_str(), duration, counts.c_str(), repeat);
  for (const Build& b : builds) std::printf("# %-8s %s\n", b.name.c_str(), b.slosh.c_str());
  std::printf("# cache-line round trip between two threads, before: %.0f ns\n",
              cache_line_round_trip());
  std::printf("# core clock: %.2f GHz (a chain of dependent additions)\n", core_clock_ghz());
  std::fflush(stdout);
  // build, threads, preset
  std::map<std::string, std::map<int, std::map<std::string, std::vector<Sample>>>> samples;
  const std::string out_path = std::string(dir) + "/result.json";
  for (int r = 0; r < repeat; ++r)
    for (const std::string& preset : presets)
      for (int threads : thread_counts)
        for (const Build& b : builds)
          samples[b.name][threads][preset].push_back(run_once(b.slosh, jobs[preset], out_path, threads));

  std::printf("# cache-line round trip between two threads, after: %.0f ns\n",
              cache_line_round_trip());
  std::printf("%-9s %-9s %7s %9s %9s %10s %9s %16s %9s %9s  %s\n", "preset", "build", "threads",
              "steps", "wall_s", "us/step", "pairs", "kernel_evals/s", "x_faster", "x_threads",
              "status");
  for (const std::string& preset : presets) {
    std::map<int, double> this_wall;       // threads -> this build's median
    std::map<std::string, double> first;   // build -> median on the first thread count
    double pairs = 0.0;
    for (int threads : thread_counts)
      for (const Build& b : builds) {
        const std::vector<Sample>& runs = samples[b.name][threads][preset];
        std::vector<double> walls;
        for (const Sample& s : runs) walls.push_back(s.wall);
        const double wall = median(walls);
        const Sample& last = runs.back();
        if (b.name == "this") {
          this_wall[threads] = wall;
          if (pairs == 0.0) pairs = last.pairs_per_step;
        }
        if (!first.count(b.name)) first[b.name] = wall;
        const double per_step = wall / double(last.steps);
        std::printf("%-9s %-9s %7d %9lld %9.3f %10.2f %9.0f %16.3e %9.2f %9.2f  %s\n",
                    preset.c_str(), b.name.c_str(), threads, static_cast<long long>(last.steps),
                    wall, 1e6 * per_step, pairs, pairs / per_step,
                    b.name == "this" ? 1.0 : wall / this_wall[threads], first[b.name] / wall,
                    last.status.c_str());
      }
  }
  std::remove(out_path.c_str());
  for (const auto& [preset, path] : jobs) std::remove(path.c_str());
  rmdir(dir);
  return 0;
}
