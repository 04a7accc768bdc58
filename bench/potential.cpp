// The potential-flow model's figures (docs/potential.md):
//   bench_potential converge   grid ladder on the paper tank: first-mode frequency error of a
//                              10 um free oscillation, and the deviation from the linear modal
//                              model (400 modes, undamped) under a 10 s sine at 0.9 f1 of 41 um,
//                              with the wall time per simulated second; observed orders
//   bench_potential faltinsen  Faltinsen et al. (2000) Fig. 7 (--data FILE): RMS error at the
//                              gauge for three start-up conventions of the forcing
//   bench_potential paper      the paper tank under El Centro I-ELC180 (--record FILE) scaled to
//                              0.05 ... 0.2457 g, 40 s: status, stop, peaks, cost
//   bench_potential sph        the potential model as the reference of the SPH presets where it
//                              stays in range: El Centro at 0.05 g, 0-15 s, the paper tank
//   bench_potential violent    against the converged SPH reference of case (i) of
//                              docs/convergence.md (--reference FILE, default
//                              docs/convergence_sine05.json: its reference level's ensemble-mean
//                              elevation at 0.01 m) over the time the potential model stays in
//                              range, grid ladder 40 x 10 ... 120 x 30
// Output: Markdown tables on stdout.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/api/job.hpp"
#include "slosh/core/linear_model.hpp"
#include "slosh/core/run.hpp"
#include "slosh/core/potential_model.hpp"
#include "support/analysis.hpp"
#include "support/cases.hpp"

namespace {

using namespace slosh;
constexpr double kPi = std::numbers::pi;

template <class F>
core::Accelerogram sampled(double duration, double dt, F accel) {
  std::vector<double> a;
  for (int k = 0; k * dt <= duration + 1e-12; ++k) a.push_back(accel(k * dt));
  return core::Accelerogram::uniform(dt, a);
}

// The grid nx x nx/4 with the laminar damping of the tank (the model's defaults but the grid).
core::PotentialSpec laminar_grid(const core::TankSpec& tank, int nx) {
  core::PotentialSpec spec;
  spec.cells_x = nx;
  spec.cells_y = nx / 4;
  spec.damping_ratio = core::laminar_damping_ratio(tank, core::FluidSpec{});
  return spec;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

int converge() {
  const core::TankSpec tank;
  const double w1 = core::sloshing_omega(tank.length, tank.fill_height, 1);
  const core::Accelerogram quiet = sampled(6.0, 0.01, [](double) { return 0.0; });
  const core::Accelerogram sine =
      sampled(10.0, 0.005, [](double t) { return 4.9e-4 * std::sin(2.0 * kPi * 0.9 * 1.1313 * t); });
  core::OutputSpec wall;
  wall.interval = 0.01;
  wall.probes = {{"left", 0.0}};
  const core::RunResult lin = core::run_linear(tank, core::FluidSpec{}, {0.0, 400}, sine, wall);
  const double peak = max_abs(lin.probes[0].elevation);
  std::printf("| grid | dt (s) | frequency error | max deviation from linear / peak | CPU s per simulated s |\n");
  std::printf("|---|---|---|---|---|\n");
  std::vector<double> n, ef, el;
  for (int nx : {20, 40, 60, 80}) {
    const int ny = nx / 4;
    core::PotentialSpec spec;
    spec.cells_x = nx;
    spec.cells_y = ny;
    spec.damping_ratio = 0.0;
    // free oscillation eta = a cos(k1 x), beta_1 projected, frequency from its zero crossings
    core::PotentialStart start;
    core::OutputSpec nodes;
    nodes.interval = 0.01;
    for (int i = 0; i <= nx; ++i) {
      start.eta.push_back(1e-5 * std::cos(kPi * i / nx));
      std::string name = "n";
      name += std::to_string(i);
      nodes.probes.push_back({name, i * tank.length / nx});
    }
    const core::RunResult fr = core::run_potential(tank, core::FluidSpec{}, spec, quiet, nodes, {}, &start);
    std::vector<double> b(fr.time.size(), 0.0);
    for (std::size_t j = 0; j < fr.time.size(); ++j)
      for (int i = 0; i <= nx; ++i)
        b[j] += (i == 0 || i == nx ? 1.0 : 2.0) / nx * fr.probes[i].elevation[j] * std::cos(kPi * i / nx);
    std::vector<double> zc;
    for (std::size_t j = 1; j < b.size(); ++j)
      if ((b[j - 1] > 0.0) != (b[j] > 0.0))
        zc.push_back(fr.time[j - 1] + 0.01 * b[j - 1] / (b[j - 1] - b[j]));
    const double w = kPi * double(zc.size() - 1) / (zc.back() - zc.front());
    const std::clock_t c0 = std::clock();
    const core::RunResult p = core::run_potential(tank, core::FluidSpec{}, spec, sine, wall);
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    double dev = 0.0;
    for (std::size_t k = 0; k < p.time.size() && k < lin.time.size(); ++k)
      dev = std::max(dev, std::abs(p.probes[0].elevation[k] - lin.probes[0].elevation[k]));
    const double dt = 0.01 / std::ceil(0.01 / core::potential_time_step(tank, spec) - 1e-9);
    std::printf("| %d x %d | %.4g | %+.3e | %.4f | %.3f |\n", nx, ny, dt, w / w1 - 1.0, dev / peak,
                cpu / 10.0);
    n.push_back(nx);
    ef.push_back(std::abs(w / w1 - 1.0));
    el.push_back(dev / peak);
  }
  const std::vector<double> of = bench::observed_orders(n, ef), ol = bench::observed_orders(n, el);
  std::printf("\nobserved orders, frequency:");
  for (double o : of) std::printf(" %.2f", o);
  std::printf("; deviation from linear:");
  for (double o : ol) std::printf(" %.2f", o);
  std::printf("\n");
  return 0;
}

int faltinsen(const std::string& data_path) {
  const bench::TwoColumns data = bench::read_two_columns(data_path);
  const core::TankSpec tank{1.73, 1.0, 1.15, 0.6};
  const double A = 0.032, w = 2.0 * kPi / 1.3, T = 1.3;
  struct Start {
    const char* name;
    std::function<double(double)> accel;
  };
  // the tank displacement X(t) and so a_g = X''; the liquid at rest relative to the tank at
  // t = 0 in every case, and at rest absolutely except in the fourth
  const std::vector<Start> starts = {
      {"X = A cos(w t): at rest, displaced by A (the project's convention)",
       [&](double t) { return -A * w * w * std::cos(w * t); }},
      {"X = A sin(w t): impulsive start at speed A w (half-sine pulse of 20 ms)",
       [&](double t) {
         const double tau = 0.02;
         const double kick = t < tau ? 0.5 * kPi * A * w / tau * std::sin(kPi * t / tau) : 0.0;
         return kick - A * w * w * std::sin(w * t);
       }},
      {"X = A sin(w t), the liquid moving with the tank at A w at t = 0 (no kick)",
       [&](double t) { return -A * w * w * std::sin(w * t); }},
      {"X = A r(t) sin(w t), r ramped 0 -> 1 over one period (r = (1 - cos(pi t / T)) / 2)",
       [&](double t) {
         // X'' of the product, exact
         const double r = t < T ? 0.5 * (1.0 - std::cos(kPi * t / T)) : 1.0;
         const double r1 = t < T ? 0.5 * kPi / T * std::sin(kPi * t / T) : 0.0;
         const double r2 = t < T ? 0.5 * (kPi / T) * (kPi / T) * std::cos(kPi * t / T) : 0.0;
         return A * (r2 * std::sin(w * t) + 2.0 * r1 * w * std::cos(w * t) - r * w * w * std::sin(w * t));
       }},
      {"X = A r(t) cos(w t), r ramped 0 -> 1 over one period (as above)",
       [&](double t) {
         const double r = t < T ? 0.5 * (1.0 - std::cos(kPi * t / T)) : 1.0;
         const double r1 = t < T ? 0.5 * kPi / T * std::sin(kPi * t / T) : 0.0;
         const double r2 = t < T ? 0.5 * (kPi / T) * (kPi / T) * std::cos(kPi * t / T) : 0.0;
         return A * (r2 * std::cos(w * t) - 2.0 * r1 * w * std::sin(w * t) - r * w * w * std::cos(w * t));
       }},
  };
  core::PotentialSpec spec;
  spec.cells_x = 80;
  spec.cells_y = 20;
  spec.damping_ratio = core::laminar_damping_ratio(tank, core::FluidSpec{});
  core::OutputSpec out;
  out.interval = 0.005;
  out.probes = {{"gauge", 0.05}};
  std::printf("Faltinsen et al. (2000) Fig. 7, gauge 0.05 m, 0-10 s, potential %d x %d, zeta %.5f\n\n",
              spec.cells_x, spec.cells_y, spec.damping_ratio);
  std::printf("| start-up | model | status | RMS error (mm) | RMS error / RMS measured | max (mm; measured %.0f) | min (mm; measured %.0f) | first trough (mm; measured) | wall (s) |\n",
              1e3 * *std::max_element(data.y.begin(), data.y.end()),
              1e3 * *std::min_element(data.y.begin(), data.y.end()));
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  // the first trough of the data: its minimum before 0.8 s
  double data_trough = 0.0;
  for (std::size_t k = 0; k < data.x.size(); ++k)
    if (data.x[k] < 0.8) data_trough = std::min(data_trough, data.y[k]);
  for (const Start& s : starts) {
    const core::Accelerogram rec = sampled(10.0, 0.001, s.accel);
    const core::RunResult p = core::run_potential(tank, core::FluidSpec{}, spec, rec, out);
    const core::RunResult l = core::run_linear(tank, core::FluidSpec{}, {spec.damping_ratio, 25}, rec, out);
    for (const core::RunResult* r : {&p, &l}) {
      const bench::TraceError e =
          bench::compare_traces(r->time, r->probes[0].elevation, data.x, data.y, 0.0, 10.0);
      double trough = 0.0;
      for (std::size_t k = 0; k < r->time.size(); ++k)
        if (r->time[k] < 0.8) trough = std::min(trough, r->probes[0].elevation[k]);
      std::printf("| %s | %s | %s | %.1f | %.3f | %.0f | %.0f | %.1f (%.1f) | %.2f |\n", s.name,
                  r->model.c_str(), core::to_string(r->status), 1e3 * e.rms, e.rms_relative,
                  1e3 * e.max_computed, 1e3 * e.min_computed, 1e3 * trough, 1e3 * data_trough,
                  r->diagnostics.wall_seconds);
      if (r->status != core::RunStatus::kSucceeded) std::printf("|  | reason: %s |||||||\n", r->reason.c_str());
    }
  }
  return 0;
}

int paper(const std::string& record_path) {
  const core::TankSpec tank;
  core::PotentialSpec spec;  // the defaults
  spec.damping_ratio = core::laminar_damping_ratio(tank, core::FluidSpec{});
  core::OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}, {"right", 0.39}};
  std::printf("paper tank, El Centro I-ELC180, 40 s, potential %d x %d (defaults), zeta %.5f\n\n",
              spec.cells_x, spec.cells_y, spec.damping_ratio);
  std::printf("| PGA (g) | status | end (s) | left max (m) | right max (m) | max abs base shear (N/m) | steps | CPU (s) | CPU s per simulated s | linear left max (m) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (double pga : {0.02, 0.05, 0.1, 0.15, 0.2457}) {
    const core::Accelerogram rec = bench::load_scaled_record(record_path, pga);
    const std::clock_t c0 = std::clock();
    const core::RunResult r = core::run_potential(tank, core::FluidSpec{}, spec, rec, out);
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    const core::RunResult l = core::run_linear(tank, core::FluidSpec{}, {spec.damping_ratio, 25}, rec, out);
    const double simulated = r.end_time - rec.start_time();
    std::printf("| %.4g | %s | %.2f | %.4f | %.4f | %.1f | %lld | %.2f | %.3f | %.4f |\n", pga,
                core::to_string(r.status), r.end_time, r.probes[0].peak.max, r.probes[1].peak.max,
                r.force_max_abs, static_cast<long long>(r.diagnostics.steps), cpu,
                simulated > 0.0 ? cpu / simulated : 0.0, l.probes[0].peak.max);
    if (r.status != core::RunStatus::kSucceeded) std::printf("|  | %s |||||||||\n", r.reason.c_str());
  }
  return 0;
}

// The SPH presets against the potential model (60 x 15 and 80 x 20) on a motion that stays in
// the potential model's range: peaks at the gauges 0.01 m and 0.39 m from the walls, and the
// RMS difference of the left gauge from the finest potential run over the window.
int sph(const std::string& record_path) {
  const core::TankSpec tank;
  const double end = 15.0;
  const core::Accelerogram rec = bench::load_scaled_record(record_path, 0.05).window(0.0, end);
  core::OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}, {"right", 0.39}};
  struct Row {
    std::string name;
    core::RunResult r;
    double cpu;
  };
  std::vector<Row> rows;
  for (int nx : {80, 60, 40}) {
    const core::PotentialSpec spec = laminar_grid(tank, nx);
    const std::clock_t c0 = std::clock();
    core::RunResult r = core::run_potential(tank, core::FluidSpec{}, spec, rec, out);
    rows.push_back({"potential " + std::to_string(nx) + " x " + std::to_string(nx / 4), std::move(r),
                    double(std::clock() - c0) / CLOCKS_PER_SEC});
  }
  for (const char* preset : {"fast", "paper", "accurate"}) {
    const core::NumericsSpec n = *api::preset_numerics(preset);
    const core::SimParams p = core::derive_params(tank, core::FluidSpec{}, n, rec.info().pga);
    const std::clock_t c0 = std::clock();
    core::RunResult r = core::run_sph(p, rec, out);
    rows.push_back({std::string("SPH ") + preset, std::move(r), double(std::clock() - c0) / CLOCKS_PER_SEC});
  }
  // the reference: the finest potential run; the comparison window ends where it stopped
  const core::RunResult& ref = rows[0].r;
  const double t1 = ref.time.back();
  std::printf("paper tank, El Centro I-ELC180 at 0.05 g, 0-%.0f s; reference: %s, compared over 0-%.2f s\n\n",
              end, rows[0].name.c_str(), t1);
  std::printf("| model | status | end (s) | left max to %.2f s (m) | right max to %.2f s (m) | RMS left - reference (m) | / RMS reference | CPU (s) |\n", t1, t1);
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    const bench::TraceError e = bench::compare_traces(row.r.time, row.r.probes[0].elevation, ref.time,
                                                      ref.probes[0].elevation, 0.0, t1);
    const bench::TraceError er = bench::compare_traces(row.r.time, row.r.probes[1].elevation, ref.time,
                                                       ref.probes[1].elevation, 0.0, t1);
    std::printf("| %s | %s | %.2f | %.4f | %.4f | %.4f | %.3f | %.1f |\n", row.name.c_str(),
                core::to_string(row.r.status), row.r.end_time, e.max_computed, er.max_computed, e.rms,
                e.rms_relative, row.cpu);
    if (row.r.status != core::RunStatus::kSucceeded) std::printf("|  | %s |||||||\n", row.r.reason.c_str());
  }
  return 0;
}

// Case (i) of docs/convergence.md: 0.5 sin(2 pi t) m/s^2 for 10 s in the paper tank, as
// bench_converge samples it (every 5 ms from t = 0), against the reference level's ensemble-mean
// elevation at 0.01 m. The potential model stops where the near-resonant wave steepens past
// its limits; the comparison window ends at the earliest stop of the ladder, so that every grid
// is compared over the same time.
int violent(const std::string& reference_path) {
  std::ifstream in(reference_path);
  if (!in) throw std::runtime_error(reference_path + ": cannot open (give --reference)");
  const nlohmann::json doc = nlohmann::json::parse(in);
  const nlohmann::json& c = doc.at("cases").at("sine05");
  const std::vector<double> ref_t = c.at("reference_series").at("time").get<std::vector<double>>();
  const std::vector<double> ref_y = c.at("reference_series").at("mean_left").get<std::vector<double>>();
  if (ref_t.empty() || ref_t.size() != ref_y.size())
    throw std::runtime_error(reference_path + ": no reference series (run bench_converge again)");
  const int across = c.at("reference_level").get<int>();
  int members = 0;
  for (const auto& l : c.at("levels"))
    if (l.at("particles_x").get<int>() == across) members = l.at("succeeded").get<int>();

  const core::TankSpec tank;
  const core::Accelerogram rec = sampled(10.0, 0.005, [](double t) { return 0.5 * std::sin(2.0 * kPi * t); });
  core::OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}, {"right", 0.39}};
  struct Row {
    int nx;
    core::RunResult r;
    double cpu;
  };
  std::vector<Row> rows;
  double t1 = 10.0;
  for (int nx : {40, 60, 80, 120}) {
    const core::PotentialSpec spec = laminar_grid(tank, nx);
    const std::clock_t c0 = std::clock();
    core::RunResult r = core::run_potential(tank, core::FluidSpec{}, spec, rec, out);
    t1 = std::min(t1, r.end_time);
    rows.push_back({nx, std::move(r), double(std::clock() - c0) / CLOCKS_PER_SEC});
  }
  std::printf("paper tank, 0.5 sin(2 pi t) m/s^2, 0-10 s; reference: %s, SPH %d across, %d-member "
              "mean at 0.01 m; compared over 0-%.2f s (the earliest stop of the ladder)\n\n",
              reference_path.c_str(), across, members, t1);
  std::printf("| potential grid | status | stop (s) | left max to %.2f s (m) | SPH reference max (m) | "
              "left min to %.2f s (m) | SPH reference min (m) | RMS difference (m) | / RMS reference | CPU (s) |\n",
              t1, t1);
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    const bench::TraceError e =
        bench::compare_traces(row.r.time, row.r.probes[0].elevation, ref_t, ref_y, 0.0, t1);
    std::printf("| %d x %d | %s | %.2f | %.4f | %.4f | %.4f | %.4f | %.4f | %.3f | %.1f |\n", row.nx,
                row.nx / 4, core::to_string(row.r.status), row.r.end_time, e.max_computed,
                e.max_reference, e.min_computed, e.min_reference, e.rms, e.rms_relative, row.cpu);
  }
  for (const Row& row : rows)
    if (row.r.status != core::RunStatus::kSucceeded)
      std::printf("\n%d x %d: %s", row.nx, row.nx / 4, row.r.reason.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string command = argc > 1 ? argv[1] : "";
  std::string data = std::string(SLOSH_SHARED_DIR) + "/data/validation/faltinsen2000_fig7_digitized.csv";
  std::string record = std::string(SLOSH_SHARED_DIR) + "/data/ground_motions/I-ELC180.AT2";
  std::string reference = std::string(SLOSH_DOCS_DIR) + "/convergence_sine05.json";
  for (int k = 2; k + 1 < argc; k += 2) {
    if (std::strcmp(argv[k], "--data") == 0) data = argv[k + 1];
    else if (std::strcmp(argv[k], "--record") == 0) record = argv[k + 1];
    else if (std::strcmp(argv[k], "--reference") == 0) reference = argv[k + 1];
  }
  try {
    if (command == "converge") return converge();
    if (command == "faltinsen") return faltinsen(data);
    if (command == "paper") return paper(record);
    if (command == "sph") return sph(record);
    if (command == "violent") return violent(reference);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_potential: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: bench_potential converge|faltinsen|paper|sph|violent [--data FILE] [--record FILE] "
               "[--reference FILE]\n");
  return 2;
}
