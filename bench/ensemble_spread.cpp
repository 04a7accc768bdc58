// How much the answer to a chaotic flow spreads: the peaks of ensemble members (initial
// positions perturbed by 1e-6 of the spacing, slosh/core/ensemble.hpp) against the spread of the
// same peaks across resolutions and output intervals. Prints a table and, with --json, writes
// the figures (docs/ensembles.md). Asserts nothing itself; tests/bench checks its output.
//
//   bench_ensemble [--case elcentro|sine] [--preset paper] [--members 32] [--subset 8] [--seed 1]
//                  [--threads 2] [--duration S] [--amplitude A] [--resolutions 40,60,80]
//                  [--intervals 0.02] [--record RECORD.AT2] [--json OUT.json] [--smoke]
//
// Cases, in the paper's tank (0.4 x 0.4 m, 0.1 m of water): elcentro, I-ELC180 scaled to
// 0.2457 g (seed section 3.3), 40 s; sine, A sin(2 pi t) m/s^2 (A = 0.5 by default; the first
// mode is at 1.13 Hz), 10 s. Quantities: the peak elevation at 0.01 m and 0.39 m from the left
// wall and the max |base shear|. --subset gives the statistics of the first members too (the
// same members: an ensemble of 8 is the first 8 of one of 32 with the same seed).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"
#include "slosh/core/ensemble.hpp"
#include "support/violent_cases.hpp"

namespace {

using nlohmann::json;

struct Options {
  std::string kase = "elcentro", preset = "paper", json_out;
  std::string record = std::string(SLOSH_SHARED_DIR) + "/data/ground_motions/I-ELC180.AT2";
  int members = 32, subset = 8, threads = 2;
  std::uint64_t seed = 1;
  double duration = -1.0;   // s; -1: the case's own (40 s or 10 s)
  double amplitude = 0.5;   // m/s^2, the sine's
  std::vector<int> resolutions = {40, 60, 80};
  std::vector<double> intervals = {0.02};  // s, beside the ensemble's 0.01
};

[[noreturn]] void fail(const std::string& why) {
  std::fprintf(stderr, "bench_ensemble: %s\n", why.c_str());
  std::exit(1);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(a + " needs a value");
      return argv[++i];
    };
    if (a == "--case") o.kase = value();
    else if (a == "--preset") o.preset = value();
    else if (a == "--members") o.members = std::stoi(value());
    else if (a == "--subset") o.subset = std::stoi(value());
    else if (a == "--threads") o.threads = std::stoi(value());
    else if (a == "--seed") o.seed = std::stoull(value());
    else if (a == "--duration") o.duration = std::stod(value());
    else if (a == "--amplitude") o.amplitude = std::stod(value());
    else if (a == "--record") o.record = value();
    else if (a == "--json") o.json_out = value();
    else if (a == "--resolutions") {
      o.resolutions.clear();
      for (const std::string& s : slosh::bench::split_commas(value())) o.resolutions.push_back(std::stoi(s));
    } else if (a == "--intervals") {
      o.intervals.clear();
      for (const std::string& s : slosh::bench::split_commas(value())) o.intervals.push_back(std::stod(s));
    } else if (a == "--smoke") {  // seconds: the pipeline, not the figures
      o.preset = "fast";
      o.members = 4;
      o.subset = 2;
      o.duration = 0.5;
      o.resolutions = {20, 24};
    } else {
      fail("unknown argument " + a + " (see the comment at the top of bench/ensemble_spread.cpp)");
    }
  }
  if (o.kase != "elcentro" && o.kase != "sine") fail("--case must be elcentro or sine");
  if (o.subset < 2 || o.subset > o.members) fail("--subset must be from 2 to --members");
  return o;
}

json job_document(const Options& o) {
  json doc = slosh::bench::paper_tank_job();
  doc["numerics"] = {{"preset", o.preset}};
  if (o.kase == "elcentro") {
    doc["excitation"] = slosh::bench::elcentro_excitation(o.record, o.duration);
    if (doc["excitation"].is_null()) fail("cannot read the record " + o.record + " (give --record)");
  } else {
    doc["excitation"] = slosh::bench::sine_excitation(o.amplitude, o.duration > 0 ? o.duration : 10.0);
  }
  return doc;
}

struct Peaks {
  double left = 0.0, right = 0.0, force = 0.0;  // m, m, N/m
};

Peaks peaks_of(const slosh::core::RunResult& r) {
  return {r.probes[0].peak.max, r.probes[1].peak.max, r.force_max_abs};
}

slosh::core::RunResult run(const json& doc, int threads, const char* what) {
  slosh::api::JobSpec job;
  try {
    job = slosh::api::parse_job(doc);
  } catch (const std::exception& e) {
    fail(std::string(what) + ": " + e.what());
  }
  slosh::core::RunControl control;
  control.threads = threads;
  slosh::core::RunResult r = slosh::api::run_job(job, control);
  std::fprintf(stderr, "bench_ensemble: %s: %s in %.1f s\n", what,
               slosh::core::to_string(r.status), r.diagnostics.wall_seconds);
  return r;
}

json stats_json(const slosh::core::EnsembleStats& s) {
  return {{"mean", s.mean}, {"sd", s.sd}, {"min", s.min}, {"max", s.max}, {"p84", s.p84},
          {"cv", s.mean != 0.0 ? s.sd / std::abs(s.mean) : 0.0}};
}

void print_row(const char* label, const char* quantity, const slosh::core::EnsembleStats& s,
               const char* unit) {
  std::printf("%-24s %-6s mean %9.4f  sd %8.4f (%5.1f %%)  min %9.4f  max %9.4f  p84 %9.4f %s\n",
              label, quantity, s.mean, s.sd, s.mean != 0.0 ? 100.0 * s.sd / std::abs(s.mean) : 0.0,
              s.min, s.max, s.p84, unit);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  json doc = job_document(o);
  json out = {{"case", o.kase}, {"preset", o.preset}, {"members", o.members},
              {"subset", o.subset}, {"seed", o.seed}};
  if (o.kase == "sine") out["amplitude"] = o.amplitude;

  // the ensemble
  json ens_doc = doc;
  ens_doc["ensemble"] = {{"members", o.members}, {"seed", o.seed}};
  const slosh::core::RunResult ens = run(ens_doc, o.threads, "ensemble");
  if (!ens.ensemble) fail("the ensemble did not run");
  const slosh::core::EnsembleResult& e = *ens.ensemble;
  const Peaks p0 = peaks_of(ens);
  out["member0"] = {{"left", p0.left}, {"right", p0.right}, {"force", p0.force}};
  out["wall_seconds"] = ens.diagnostics.wall_seconds;
  out["succeeded"] = e.succeeded;
  std::printf("%s, preset %s, %d members (seed %llu), %d succeeded, %.0f s wall on %d threads\n",
              o.kase.c_str(), o.preset.c_str(), e.members, static_cast<unsigned long long>(o.seed),
              e.succeeded,
              ens.diagnostics.wall_seconds, o.threads);
  for (int n : {o.subset, o.members}) {
    std::vector<double> left, right, force;
    for (int k = 0; k < n; ++k) {
      const slosh::core::EnsembleMember& m = e.member[std::size_t(k)];
      if (m.status != slosh::core::RunStatus::kSucceeded) continue;
      left.push_back(m.probes[0].max);
      right.push_back(m.probes[1].max);
      force.push_back(m.force_max_abs);
    }
    const auto sl = slosh::core::ensemble_stats(left), sr = slosh::core::ensemble_stats(right),
               sf = slosh::core::ensemble_stats(force);
    const std::string label = std::to_string(n) + " members";
    print_row(label.c_str(), "left", sl, "m");
    print_row(label.c_str(), "right", sr, "m");
    print_row(label.c_str(), "force", sf, "N/m");
    out["ensembles"][std::to_string(n)] = {{"left", stats_json(sl)}, {"right", stats_json(sr)},
                                           {"force", stats_json(sf)}};
  }

  // member 0 (the unperturbed lattice) at other resolutions
  std::vector<double> left, right, force;
  for (int nx : o.resolutions) {
    json d = doc;
    d["numerics"]["particles_x"] = nx;
    const std::string what = "particles_x " + std::to_string(nx);
    const slosh::core::RunResult r = run(d, 1, what.c_str());
    const Peaks p = peaks_of(r);
    std::printf("%-24s left %9.4f m  right %9.4f m  force %9.2f N/m  (%s, %.0f s)\n", what.c_str(),
                p.left, p.right, p.force, slosh::core::to_string(r.status), r.diagnostics.wall_seconds);
    out["resolutions"].push_back({{"particles_x", nx}, {"status", slosh::core::to_string(r.status)},
                                  {"left", p.left}, {"right", p.right}, {"force", p.force},
                                  {"wall_seconds", r.diagnostics.wall_seconds}});
    if (r.status == slosh::core::RunStatus::kSucceeded) {
      left.push_back(p.left);
      right.push_back(p.right);
      force.push_back(p.force);
    }
  }
  const auto rl = slosh::core::ensemble_stats(left), rr = slosh::core::ensemble_stats(right),
             rf = slosh::core::ensemble_stats(force);
  print_row("across resolutions", "left", rl, "m");
  print_row("across resolutions", "right", rr, "m");
  print_row("across resolutions", "force", rf, "N/m");
  out["across_resolutions"] = {{"left", stats_json(rl)}, {"right", stats_json(rr)},
                               {"force", stats_json(rf)}};

  // member 0 at other output intervals: the same run since sampling does not perturb it
  double worst = 0.0;
  for (double interval : o.intervals) {
    json d = doc;
    d["output"]["interval"] = interval;
    const std::string what = "interval " + std::to_string(interval);
    const Peaks p = peaks_of(run(d, 1, what.c_str()));
    const double diff = std::abs(p.force - p0.force) / p0.force;
    worst = std::max(worst, diff);
    std::printf("%-24s left %9.4f m  right %9.4f m  force %9.2f N/m\n", what.c_str(), p.left,
                p.right, p.force);
    out["intervals"].push_back({{"interval", interval}, {"left", p.left}, {"right", p.right},
                                {"force", p.force}});
  }
  std::printf("largest change of the max |base shear| across the output intervals: %.3g %%\n",
              100.0 * worst);
  if (!o.json_out.empty()) {
    std::ofstream f(o.json_out);
    f << out.dump(2) << "\n";
    if (!f) fail("cannot write " + o.json_out);
  }
  return 0;
}
