// A converged reference for the violent regime: ensembles of the most consistent scheme at
// successive resolutions (each twice the last), the observed order of convergence and the
// Richardson estimate of the remaining error, with the ensemble's standard error as the noise
// floor. Prints a table and, with --json, writes the figures (docs/convergence.md). Asserts
// nothing itself; tests/bench checks its output.
//
//   bench_converge [--cases sine05,sine15,elcentro] [--ladder 30,60,120,240] [--members 8]
//                  [--finest-members 4] [--threads 2] [--duration S] [--scheme reference|paper|
//                  fast|accurate] [--b-coefficient B] [--record RECORD.AT2] [--json OUT.json]
//                  [--cache DIR] [--smoke]
//
// Cases, in the paper's tank (0.4 x 0.4 m, 0.1 m of water): sine05, 0.5 sin(2 pi t) m/s^2 for
// 10 s (near the first mode, 1.13 Hz; run-up without roof contact); sine15, the same at
// 1.5 m/s^2; elcentro, I-ELC180 scaled to 0.2457 g, 40 s (seed section 3.3). Quantities: the
// ensemble-mean peak elevation at 0.01 m and 0.39 m from the left wall, the ensemble-mean max
// |base shear|, and the RMS difference of the ensemble-mean elevation at 0.01 m from the finest
// level's over the window before the finest level's members decorrelate.
//
// --b-coefficient B sets the Tait stiffness of every level (seed eq. 13; c0 = sqrt(B g h_l), the
// scheme's own, 200, when not given): roof impacts need c0 of ten times the largest speed
// (docs/convergence.md, case ii). The base shear's window (0.01 s) and the settling (0.5 s,
// damping time 0.1 s) stay those of the paper's stiffness, so that every stiffness measures
// the same quantity (a job scales both with the acoustic time unless given, docs/job.md).
//
// --cache DIR keeps each level's figures and ensemble-mean series in DIR (one file per case,
// scheme, resolution, members and duration, written when the level finishes) and reads a level
// from there instead of running it again: a study that stops (a session's end, a lost machine)
// goes on where it stopped, and a longer ladder re-uses the shorter one's levels. A file counts
// for the same effective numerics and excitation only; it does not know the engine's code, so
// clear the directory when the engine changes.
//
// The reference scheme (each choice and its source in docs/convergence.md): Wendland C2 at
// h = 3 dx; the symplectic integrator with the automatic step, its acoustic criterion on the
// local sound speed c0 (rho / rho0)^3; delta-SPH density diffusion (delta 0.1) in the
// hydrostatic form of Fourtakas et al. (2019); ghost pressures corrected by the body force
// across the wall; 0.5 s of settling at rest.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/api/job.hpp"
#include "slosh/api/numerics_table.hpp"
#include "slosh/api/runner.hpp"
#include "slosh/core/ensemble.hpp"
#include "support/violent_cases.hpp"

namespace {

using nlohmann::json;

struct Options {
  std::vector<std::string> cases = {"sine05", "sine15"};
  std::vector<int> ladder = {30, 60, 120, 240};
  int members = 8, finest_members = 4, threads = 2;
  double duration = -1.0;  // s; -1: the case's own
  double b_coefficient = 0.0;  // 0: the scheme's own
  std::string scheme = "reference", json_out, cache;
  std::string record = std::string(SLOSH_SHARED_DIR) + "/data/ground_motions/I-ELC180.AT2";
};

[[noreturn]] void fail(const std::string& why) {
  std::fprintf(stderr, "bench_converge: %s\n", why.c_str());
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
    if (a == "--cases") o.cases = slosh::bench::split_commas(value());
    else if (a == "--ladder") {
      o.ladder.clear();
      for (const std::string& s : slosh::bench::split_commas(value())) o.ladder.push_back(std::stoi(s));
    } else if (a == "--members") o.members = std::stoi(value());
    else if (a == "--finest-members") o.finest_members = std::stoi(value());
    else if (a == "--threads") o.threads = std::stoi(value());
    else if (a == "--duration") o.duration = std::stod(value());
    else if (a == "--scheme") o.scheme = value();
    else if (a == "--b-coefficient") {
      o.b_coefficient = std::stod(value());
      if (!(o.b_coefficient > 0.0)) fail("--b-coefficient must be positive");
    }
    else if (a == "--record") o.record = value();
    else if (a == "--json") o.json_out = value();
    else if (a == "--cache") o.cache = value();
    else if (a == "--smoke") {  // seconds: the pipeline, not the figures
      o.cases = {"sine05"};
      o.ladder = {16, 20, 24};
      o.members = 3;
      o.finest_members = 2;
      o.duration = 1.0;
    } else {
      fail("unknown argument " + a + " (see the comment at the top of bench/converge.cpp)");
    }
  }
  for (const std::string& c : o.cases)
    if (c != "sine05" && c != "sine15" && c != "elcentro") fail("unknown case " + c);
  if (o.ladder.size() < 3) fail("--ladder needs at least three resolutions");
  if (o.members < 2 || o.finest_members < 2) fail("ensembles need at least 2 members");
  return o;
}

json case_document(const Options& o, const std::string& c) {
  json doc = slosh::bench::paper_tank_job();
  if (c == "elcentro") {
    doc["excitation"] = slosh::bench::elcentro_excitation(o.record, o.duration);
    if (doc["excitation"].is_null()) fail("cannot read the record " + o.record + " (give --record)");
  } else {
    const double amplitude = c == "sine05" ? 0.5 : 1.5;  // m/s^2
    doc["excitation"] = slosh::bench::sine_excitation(amplitude, o.duration > 0 ? o.duration : 10.0);
  }
  return doc;
}

// The numerics of a level: the reference scheme, or a preset, at particles_x across.
slosh::core::NumericsSpec scheme_numerics(const std::string& scheme, int particles_x) {
  slosh::core::NumericsSpec n;
  if (scheme == "reference") {
    n.kernel = slosh::core::KernelType::kWendlandC2;
    n.beta = 3.0;
    n.integrator = slosh::core::Integrator::kSymplectic;
    n.time_step = slosh::core::TimeStepMode::kAuto;
    n.local_sound_speed = true;
    n.density_diffusion = 0.1;
    n.diffusion_form = slosh::core::DiffusionForm::kFourtakas;
    n.hydrostatic_ghosts = true;
    n.settle_time = 0.5;
  } else if (const auto preset = slosh::api::preset_numerics(scheme)) {
    n = *preset;
  } else {
    fail("unknown scheme " + scheme);
  }
  n.particles_x = particles_x;
  return n;
}

struct Level {
  int particles_x = 0, members = 0, succeeded = 0;
  slosh::core::EnsembleStats left, right, force;
  std::vector<double> time, mean_left;  // s, m: the ensemble-mean elevation at 0.01 m
  std::vector<double> low_left, high_left;
  double wall = 0.0;
  std::string status, reason;  // reason: the first member's that did not succeed
  // an ensemble of fewer than two succeeded members has no mean and no spread to speak of
  bool usable() const { return succeeded >= 2; }
};

json stats_to_json(const slosh::core::EnsembleStats& s) {
  return {{"mean", s.mean}, {"sd", s.sd}, {"min", s.min}, {"max", s.max}, {"p84", s.p84}};
}

slosh::core::EnsembleStats stats_from_json(const json& j) {
  slosh::core::EnsembleStats s;
  s.mean = j.at("mean").get<double>();
  s.sd = j.at("sd").get<double>();
  s.min = j.at("min").get<double>();
  s.max = j.at("max").get<double>();
  s.p84 = j.at("p84").get<double>();
  return s;
}

json level_to_json(const Level& l) {
  return {{"particles_x", l.particles_x}, {"members", l.members}, {"succeeded", l.succeeded},
          {"status", l.status}, {"reason", l.reason}, {"wall", l.wall},
          {"left", stats_to_json(l.left)},
          {"right", stats_to_json(l.right)}, {"force", stats_to_json(l.force)}, {"time", l.time},
          {"mean_left", l.mean_left}, {"low_left", l.low_left}, {"high_left", l.high_left}};
}

Level level_from_json(const json& j) {
  Level l;
  l.particles_x = j.at("particles_x").get<int>();
  l.members = j.at("members").get<int>();
  l.succeeded = j.at("succeeded").get<int>();
  l.status = j.at("status").get<std::string>();
  l.reason = j.value("reason", "");
  l.wall = j.at("wall").get<double>();
  l.left = stats_from_json(j.at("left"));
  l.right = stats_from_json(j.at("right"));
  l.force = stats_from_json(j.at("force"));
  l.time = j.at("time").get<std::vector<double>>();
  l.mean_left = j.at("mean_left").get<std::vector<double>>();
  l.low_left = j.at("low_left").get<std::vector<double>>();
  l.high_left = j.at("high_left").get<std::vector<double>>();
  return l;
}

// The file of a level in the cache: what the level's figures depend on is in its name.
std::string cache_path(const Options& o, const std::string& c, int particles_x, int members) {
  std::ostringstream name;
  name << c << "-" << o.scheme << "-" << particles_x << "x-" << members << "m";
  if (o.b_coefficient > 0) name << "-b" << o.b_coefficient;
  if (o.duration > 0) name << "-" << o.duration << "s";
  return (std::filesystem::path(o.cache) / (name.str() + ".json")).string();
}

slosh::api::JobSpec level_job(const Options& o, const json& doc, int particles_x, int members) {
  slosh::api::JobSpec job;
  try {
    job = slosh::api::parse_job(doc);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  job.numerics = scheme_numerics(o.scheme, particles_x);
  if (o.b_coefficient > 0) job.numerics.b_coefficient = o.b_coefficient;
  job.ensemble = slosh::core::EnsembleSpec{members, 1};
  return job;
}

Level compute_level(const Options& o, const slosh::api::JobSpec& job, int particles_x,
                    int members) {
  slosh::core::RunControl control;
  control.threads = o.threads;
  const slosh::core::RunResult r = slosh::api::run_job(job, control);
  Level l;
  l.particles_x = particles_x;
  l.members = members;
  l.status = slosh::core::to_string(r.status);
  l.wall = r.diagnostics.wall_seconds;
  const slosh::core::EnsembleResult& e = *r.ensemble;
  l.succeeded = e.succeeded;
  l.left = e.probe_max[0];
  l.right = e.probe_max[1];
  l.force = e.force_max_abs;
  l.time = r.time;
  l.mean_left.assign(r.time.size(), 0.0);
  for (const slosh::core::EnsembleMember& m : e.member) {
    if (m.status != slosh::core::RunStatus::kSucceeded) {
      if (l.reason.empty()) l.reason = m.reason;
      continue;
    }
    for (std::size_t i = 0; i < r.time.size() && i < m.elevation[0].size(); ++i)
      l.mean_left[i] += m.elevation[0][i] / double(e.succeeded);
  }
  l.low_left = e.elevation_low[0];
  l.high_left = e.elevation_high[0];
  std::fprintf(stderr, "bench_converge: %d across, %d members: %s (%d succeeded) in %.0f s%s%s\n",
               particles_x, members, l.status.c_str(), l.succeeded, l.wall,
               l.reason.empty() ? "" : "; first failure: ", l.reason.c_str());
  return l;
}

Level run_level(const Options& o, const std::string& c, const json& doc, int particles_x,
                int members) {
  const slosh::api::JobSpec job = level_job(o, doc, particles_x, members);
  if (o.cache.empty()) return compute_level(o, job, particles_x, members);
  // a cached level counts only for the same effective numerics and excitation
  const json key = {{"numerics", slosh::api::effective_numerics(slosh::api::sim_params(job))},
                    {"excitation", doc["excitation"]}};
  const std::string path = cache_path(o, c, particles_x, members);
  if (std::ifstream in{path}) {
    try {
      const json j = json::parse(in);
      if (j.at("key") == key) {
        std::fprintf(stderr, "bench_converge: %d across, %d members: read from %s\n",
                     particles_x, members, path.c_str());
        return level_from_json(j.at("level"));
      }
      std::fprintf(stderr, "bench_converge: %s holds other numerics or another excitation; "
                   "running the level again\n", path.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_converge: %s is not a level (%s); running it again\n",
                   path.c_str(), e.what());
    }
  }
  const Level l = compute_level(o, job, particles_x, members);
  std::error_code ec;
  std::filesystem::create_directories(o.cache, ec);
  std::ofstream file(path);
  file << json{{"key", key}, {"level", level_to_json(l)}}.dump() << "\n";
  if (!file) fail("cannot write " + path);
  return l;
}

// Richardson extrapolation over three levels refined by the same ratio r (q1 coarsest): the
// observed order p = ln((q1 - q2) / (q2 - q3)) / ln r and the error of q3, (q3 - q2) /
// (r^p - 1). Null where the differences do not shrink monotonically (no asymptotic
// convergence seen).
json richardson(double q1, double q2, double q3, double r) {
  const double d12 = q1 - q2, d23 = q2 - q3;
  json out = {{"finest_pair_difference", std::abs(d23)}};
  if (d12 * d23 > 0.0 && std::abs(d23) < std::abs(d12)) {
    const double p = std::log(d12 / d23) / std::log(r);
    out["order"] = p;
    out["error_estimate"] = std::abs(d23) / (std::pow(r, p) - 1.0);
    out["extrapolated"] = q3 - d23 / (std::pow(r, p) - 1.0);
  } else {
    out["order"] = nullptr;
    out["error_estimate"] = nullptr;
    out["extrapolated"] = nullptr;
  }
  return out;
}

json stats_json(const slosh::core::EnsembleStats& s, int n) {
  return {{"mean", s.mean}, {"sd", s.sd}, {"standard_error", s.sd / std::sqrt(double(n))},
          {"min", s.min}, {"max", s.max}};
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  json out = {{"scheme", o.scheme}, {"ladder", o.ladder}, {"members", o.members},
              {"finest_members", o.finest_members}, {"seed", 1}};
  if (o.b_coefficient > 0) out["b_coefficient"] = o.b_coefficient;
  for (const std::string& c : o.cases) {
    const json doc = case_document(o, c);
    std::vector<Level> levels;
    for (std::size_t k = 0; k < o.ladder.size(); ++k) {
      const bool finest = k + 1 == o.ladder.size();
      levels.push_back(run_level(o, c, doc, o.ladder[k], finest ? o.finest_members : o.members));
    }
    // the decorrelation time of the finest level: the first sample at which its members'
    // envelope at 0.01 m spans more than a tenth of its largest mean elevation
    // the finest level with a usable ensemble is what the others are compared with
    std::size_t finest = levels.size();
    for (std::size_t k = levels.size(); k-- > 0;)
      if (levels[k].usable()) {
        finest = k;
        break;
      }
    json jc;
    if (finest == levels.size()) {
      std::printf("%s (%s scheme): no level has two succeeded members\n", c.c_str(), o.scheme.c_str());
    }
    static const Level kNone;
    const Level& f = finest < levels.size() ? levels[finest] : kNone;
    // the decorrelation time of that level: the first sample at which its members' envelope
    // at 0.01 m spans more than a tenth of its largest mean elevation
    double peak = 0.0;
    for (double v : f.mean_left) peak = std::max(peak, std::abs(v));
    const std::size_t samples = std::min({f.time.size(), f.low_left.size(), f.high_left.size()});
    std::size_t t_end = samples;
    for (std::size_t i = 0; i < samples; ++i)
      if (f.high_left[i] - f.low_left[i] > 0.1 * peak) {
        t_end = i;
        break;
      }
    jc["decorrelation_time"] = t_end < samples ? json(f.time[t_end]) : json(nullptr);
    jc["reference_level"] = finest < levels.size() ? json(f.particles_x) : json(nullptr);
    // the reference level's ensemble-mean elevation at 0.01 m, for comparisons over time
    // (bench_potential reference)
    jc["reference_series"] = {{"time", f.time}, {"mean_left", f.mean_left}};
    std::printf("%s (%s scheme): members decorrelate at t = %s s\n", c.c_str(), o.scheme.c_str(),
                t_end < samples ? std::to_string(f.time[t_end]).c_str() : "(never)");
    std::printf("%6s %4s %24s %24s %24s %10s %8s\n", "across", "n", "left peak (m)",
                "right peak (m)", "max |F| (N/m)", "RMS (m)", "wall s");
    for (const Level& l : levels) {
      // RMS of the ensemble-mean elevation at 0.01 m against the reference level, before t_end
      double ss = 0.0;
      std::size_t count = 0;
      if (l.usable())
        for (std::size_t i = 0; i < t_end && i < l.mean_left.size() && i < f.mean_left.size(); ++i) {
          ss += (l.mean_left[i] - f.mean_left[i]) * (l.mean_left[i] - f.mean_left[i]);
          ++count;
        }
      const double rms = count ? std::sqrt(ss / double(count)) : 0.0;
      const double n_ok = std::max(1, l.succeeded);
      std::printf("%6d %4d %11.5f ± %-10.5f %11.5f ± %-10.5f %11.2f ± %-10.2f %10.5f %8.0f %s%s%s\n",
                  l.particles_x, l.succeeded, l.left.mean, l.left.sd / std::sqrt(n_ok),
                  l.right.mean, l.right.sd / std::sqrt(n_ok), l.force.mean,
                  l.force.sd / std::sqrt(n_ok), rms, l.wall, l.status.c_str(),
                  l.reason.empty() ? "" : ": ", l.reason.c_str());
      json jl = {{"particles_x", l.particles_x}, {"members", l.members},
                 {"succeeded", l.succeeded}, {"status", l.status},
                 {"rms_left_vs_finest", l.usable() ? json(rms) : json(nullptr)},
                 {"wall_seconds", l.wall}};
      if (!l.reason.empty()) jl["reason"] = l.reason;
      if (l.usable()) {
        jl["left"] = stats_json(l.left, l.succeeded);
        jl["right"] = stats_json(l.right, l.succeeded);
        jl["force"] = stats_json(l.force, l.succeeded);
      }
      jc["levels"].push_back(jl);
    }
    // Richardson over the three finest levels of the ladder, when all three are usable
    const std::size_t n = levels.size();
    const Level &a = levels[n - 3], &b = levels[n - 2], &z = levels[n - 1];
    if (!(a.usable() && b.usable() && z.usable())) {
      std::printf("  no convergence figures: the three finest levels do not all have two succeeded "
                  "members\n");
      jc["richardson"] = nullptr;
      out["cases"][c] = jc;
      continue;
    }
    for (const char* q : {"left", "right", "force"}) {
      auto mean = [&](const Level& l) {
        return std::string(q) == "left" ? l.left.mean : std::string(q) == "right" ? l.right.mean
                                                                                   : l.force.mean;
      };
      auto se = [&](const Level& l) {
        const auto& s = std::string(q) == "left" ? l.left : std::string(q) == "right" ? l.right
                                                                                       : l.force;
        return s.sd / std::sqrt(double(l.succeeded));
      };
      json r = richardson(mean(a), mean(b), mean(z), double(z.particles_x) / b.particles_x);
      // the noise floor: the standard error of the difference of the two finest means
      r["noise_floor"] = std::hypot(se(b), se(z));
      std::printf("  %-6s order %s, error of the finest %s, finest-pair difference %.4g, noise "
                  "floor %.3g\n", q, r["order"].is_null() ? "-" : std::to_string(r["order"].get<double>()).c_str(),
                  r["error_estimate"].is_null() ? "-" : std::to_string(r["error_estimate"].get<double>()).c_str(),
                  r["finest_pair_difference"].get<double>(), r["noise_floor"].get<double>());
      jc["richardson"][q] = r;
    }
    out["cases"][c] = jc;
  }
  if (!o.json_out.empty()) {
    std::ofstream file(o.json_out);
    file << out.dump(2) << "\n";
    if (!file) fail("cannot write " + o.json_out);
  }
  return 0;
}
