// Speed against accuracy (issue 4, part 2): sweeps resolution, time step and method options over
// two cases and charts error against run time.
//
//   bench_speed_vs_accuracy [linear|faltinsen|all] [--quick|--smoke] [--out DIR] [--data FILE]
//                           [--repeat N] [--repeat-below S] [--clock cpu|wall]
//                           [--only LABEL,...] [--jobs N] [--resume PREVIOUS.csv]
//
//   linear     free decay in the paper's tank (bench_validate linear): error = |f_SPH / f1 - 1|
//              of the first sloshing mode (THEORY.md 1.2); the RMS elevation error against the
//              linear modal solution is in the CSV too
//   faltinsen  Faltinsen et al. (2000) Fig. 7 (--data): error = RMS elevation error over 0-10 s
//              relative to the RMS of the measured elevation; peak errors in the CSV
//   violent    case (i) of docs/convergence.md, 0.5 sin(2 pi t) m/s^2 for 10 s in the paper's
//              tank (run-up past the depth): each configuration as an ensemble (--members, 8 by
//              default), error = the larger relative error of the ensemble-mean wall peaks
//              (0.01 m and 0.39 m from the left wall) against the converged reference
//              (--reference, the finest level of a bench_converge file, default
//              docs/convergence_sine05.json); the error of the ensemble-mean max |base shear|
//              is charted too (speed_violent_force.svg). Not part of "all" (tens of minutes).
//
// The violent case's cost is the CPU time of one member (the ensemble's, on one thread, over
// its members).
//
// Writes speed_<case>.csv (label, options, CPU and wall time, repeats, steps, error figures) and
// speed_<case>.svg (log-log error against cost, one marker per configuration, the Pareto front
// dashed, the paper's configuration labelled). The cost is the CPU time of the single-threaded
// run (--clock cpu, the default: what it takes on an idle core) or its wall time (--clock wall),
// each the median of --repeat runs (default 3 in the full sweep) for runs whose first CPU time
// is below --repeat-below seconds (default 3). --jobs N runs N configurations at once, each on
// its own thread (the cost is that thread's CPU time, so it does not depend on N). On this shared
// 2-core machine the wall time of one run varied by a factor 2-3 with the other jobs; the CPU time
// far less.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/core/ensemble.hpp"
#include "support/analysis.hpp"
#include "support/cases.hpp"
#include "support/pareto.hpp"
#include "support/svg.hpp"

using namespace slosh;
using namespace slosh::bench;

namespace {

enum class Mode { kFull, kQuick, kSmoke };

struct Args {
  std::string which = "all";
  Mode mode = Mode::kFull;
  std::string out = ".";
  std::string data = std::string(SLOSH_SHARED_DIR) + "/data/validation/faltinsen2000_fig7_digitized.csv";
  int repeat = 0;  // 0 = the mode's default
  double repeat_below = 3.0;
  bool wall_clock = false;        // chart wall time instead of CPU time
  std::vector<std::string> only;  // labels to run; empty = the whole sweep
  int jobs = 1;                   // configurations run at once, one thread each
  std::string resume;             // a previous CSV of the same case: its rows are kept, not rerun
  int members = 8;                // violent case: ensemble members per configuration
  std::string reference = std::string(SLOSH_DOCS_DIR) + "/convergence_sine05.json";
};

const char* kUsage =
    "usage: bench_speed_vs_accuracy [linear|faltinsen|all|violent] [--quick|--smoke]\n"
    "                               [--out DIR] [--data FILE] [--repeat N] [--repeat-below S]\n"
    "                               [--clock cpu|wall] [--only LABEL,LABEL...] [--jobs N]\n"
    "                               [--resume PREVIOUS.csv] [--members N]\n"
    "                               [--reference CONVERGENCE.json]\n";

// Density diffusion in the hydrostatic form (Fourtakas et al. 2019), ghost pressure with the
// body force, and the local sound speed in the step: the reference scheme's three options
// (docs/convergence.md), one at a time and together.
Options fourtakas(double delta = 0.1) {
  return [delta](core::NumericsSpec& n) {
    n.density_diffusion = delta;
    n.diffusion_form = core::DiffusionForm::kFourtakas;
  };
}
Options hydrostatic_ghosts() {
  return [](core::NumericsSpec& n) { n.hydrostatic_ghosts = true; };
}
Options local_sound_speed() {
  return [](core::NumericsSpec& n) { n.local_sound_speed = true; };
}

// The sweeps: one configuration per line. "paper" is the seed paper's numerics (60 across,
// spiky kernel, beta 2, AB4 + Crank-Nicolson, dt = 5e-5 s in the paper's tank, the same
// c0 dt / dx elsewhere).
std::vector<Config> sweep(Mode mode) {
  const Options symplectic_auto = all_of({symplectic(), auto_dt()});
  if (mode == Mode::kSmoke)
    return {{"paper", 12}, {"nx16", 16}, {"nx12_wendland", 12, 1, wendland(0.1)},
            potential_config("potential_20x5", 20)};
  if (mode == Mode::kQuick)
    return {
        {"nx20", 20},
        {"nx30", 30},
        {"nx40", 40},
        {"nx30_dt2", 30, 2},
        {"nx30_beta4", 30, 1, beta(4)},
        {"nx30_wendland", 30, 1, wendland()},
        {"nx30_delta0.1", 30, 1, delta_sph(0.1)},
        {"nx30_symplectic", 30, 1, symplectic()},
        {"nx30_auto", 30, 1, auto_dt()},
        {"nx30_symplectic_auto", 30, 1, symplectic_auto},
        potential_config("potential_40x10", 40),
    };
  std::vector<Config> c = {
      // resolution at the paper's options
      {"paper", 60},
      {"nx30", 30},
      {"nx40", 40},
      {"nx90", 90},
      // time step (AB4's limit is near c0 dt / h = 0.16-0.21, docs/stability.md)
      {"dt2", 60, 2},
      {"dt3", 60, 3},
      {"nx30_dt3", 30, 3},
      // smoothing length
      {"beta3", 60, 1, beta(3)},
      {"beta4", 60, 1, beta(4)},
      {"nx30_beta4", 30, 1, beta(4)},
      {"nx40_beta4", 40, 1, beta(4)},
      // kernel (Wendland C2 settles 0.5 s at rest first) and density diffusion
      {"wendland", 60, 1, wendland()},
      {"wendland_beta4", 60, 1, all_of({wendland(), beta(4)})},
      {"nx30_wendland_beta4", 30, 1, all_of({wendland(), beta(4)})},
      {"delta0.1", 60, 1, delta_sph(0.1)},
      {"nx30_delta0.1", 30, 1, delta_sph(0.1)},
      // the second integrator and the automatic time step
      {"symplectic", 60, 1, symplectic()},
      {"symplectic_dt3", 60, 3, symplectic()},
      {"auto", 60, 1, auto_dt()},
      {"symplectic_auto", 60, 1, symplectic_auto},
      {"nx30_beta4_symplectic_auto", 30, 1, all_of({beta(4), symplectic_auto})},
      {"nx40_beta4_symplectic_auto", 40, 1, all_of({beta(4), symplectic_auto})},
      {"nx90_symplectic_auto", 90, 1, symplectic_auto},
      {"nx90_beta4_symplectic_auto", 90, 1, all_of({beta(4), symplectic_auto})},
      {"wendland_beta4_symplectic_auto", 60, 1, all_of({wendland(), beta(4), symplectic_auto})},
      {"nx40_wendland_beta4_symplectic_auto", 40, 1,
       all_of({wendland(), beta(4), symplectic_auto})},
      // the presets of api/src/job.cpp (fast: with the hydrostatic density diffusion since the
      // violent chart of docs/accuracy.md section 9, without it nx30_wendland_beta3), and a
      // neighbour of the fast one
      {"fast", 30, 1, all_of({wendland(), beta(3), symplectic_auto, fourtakas()})},
      {"nx30_wendland_beta3", 30, 1, all_of({wendland(), beta(3), symplectic_auto})},
      {"nx30_wendland_beta4_symplectic_auto", 30, 1,
       all_of({wendland(), beta(4), symplectic_auto})},
      {"accurate", 80, 1, all_of({wendland(), beta(4), symplectic_auto})},
      // the third family: the fully nonlinear potential-flow model (docs/potential.md), its
      // default grid 60 x 15 and a ladder around it
      potential_config("potential_20x5", 20),
      potential_config("potential_40x10", 40),
      potential_config("potential_60x15", 60),
      potential_config("potential_80x20", 80),
  };
  return c;
}

struct Row {
  std::string label, options, status;
  double wall = 0.0, cpu = 0.0;  // s
  int repeats = 1, particles = 0;
  std::int64_t steps = 0;
  double error = std::numeric_limits<double>::quiet_NaN();  // the charted figure
  std::vector<double> extra;                                // case-specific figures
};

// The row of a configuration's run, its error still to be set.
Row row_of(const Config& c, const Timed& run) {
  return {c.label,
          run.description.empty() ? describe(run.params) : run.description,
          core::to_string(run.result.status),
          run.wall,
          run.cpu,
          run.repeats,
          run.points > 0 ? run.points : run.params.particles,
          run.result.diagnostics.steps,
          std::numeric_limits<double>::quiet_NaN(),
          {}};
}

// The rows of a CSV written by run_case (the columns it writes, in order), by label.
std::vector<Row> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (absent or unreadable)");
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    // case,label,"options",cpu_s,wall_s,repeats,steps,particles,status,error,on_front,extra...
    const std::size_t q0 = line.find('"'), q1 = line.find('"', q0 + 1);
    if (q0 == std::string::npos || q1 == std::string::npos) continue;
    Row r;
    std::istringstream head(line.substr(0, q0));
    std::string field;
    std::getline(head, field, ',');  // case
    std::getline(head, r.label, ',');
    r.options = line.substr(q0 + 1, q1 - q0 - 1);
    std::vector<std::string> f;
    std::istringstream tail(line.substr(q1 + 2));
    while (std::getline(tail, field, ',')) f.push_back(field);
    if (f.size() < 8) continue;
    r.cpu = std::stod(f[0]);
    r.wall = std::stod(f[1]);
    r.repeats = std::stoi(f[2]);
    r.steps = std::stoll(f[3]);
    r.particles = std::stoi(f[4]);
    r.status = f[5];
    r.error = std::strtod(f[6].c_str(), nullptr);  // "nan" for a failed run
    for (std::size_t k = 8; k < f.size(); ++k)
      r.extra.push_back(std::strtod(f[k].c_str(), nullptr));
    rows.push_back(std::move(r));
  }
  return rows;
}

int run_case(const Args& a, const std::string& name) {
  const RepeatPolicy policy{a.repeat > 0 ? a.repeat : (a.mode == Mode::kFull ? 3 : 1),
                            a.repeat_below};
  std::vector<Row> resumed;
  if (!a.resume.empty()) resumed = read_rows(a.resume);
  const auto resumed_row = [&](const std::string& label) {
    return std::find_if(resumed.begin(), resumed.end(),
                        [&](const Row& r) { return r.label == label; });
  };
  std::vector<Config> configs;
  std::vector<Row> kept;  // rows of the sweep taken from the resumed CSV, in sweep order
  std::vector<std::string> order;
  for (const Config& c : sweep(a.mode)) {
    if (!a.only.empty() && std::find(a.only.begin(), a.only.end(), c.label) == a.only.end())
      continue;
    order.push_back(c.label);
    if (const auto it = resumed_row(c.label); it != resumed.end())
      kept.push_back(*it);
    else
      configs.push_back(c);
  }
  if (!a.resume.empty())
    std::printf("# %zu configurations from %s, %zu to run\n", kept.size(), a.resume.c_str(),
                configs.size());
  std::vector<Row> rows(configs.size());
  std::mutex print;  // rows are printed as their runs finish, in any order with --jobs > 1
  std::string error_name, extra_names, title;
  if (name == "linear") {
    FreeDecaySetup setup;
    if (a.mode == Mode::kQuick) setup.duration = 3.5;
    if (a.mode == Mode::kSmoke) setup.duration = 2.0;
    error_name = "|f/f1 - 1| of the first mode";
    extra_names = "f_hz,freq_error,damping_ratio,rms_error_m,rms_relative";
    title = "Linear free decay, paper tank: first-mode frequency error against run time";
    std::printf("# linear free decay, %.1f s (pulse %.2f m/s^2), gauge L/6\n", setup.duration,
                setup.amplitude);
    parallel_for(int(configs.size()), a.jobs, [&](int i) {
      const Config& c = configs[i];
      const FreeDecayFigures f = run_free_decay(c, setup, policy);
      Row r = row_of(c, f.run);
      if (f.run.ok() && f.sph.crossings >= 3) r.error = std::abs(f.frequency_error);
      r.extra = {f.sph.frequency, f.frequency_error, f.sph.damping_ratio, f.vs_linear.rms,
                 f.vs_linear.rms_relative};
      const std::lock_guard<std::mutex> lock(print);
      std::printf(
          "%-28s cpu %8.2f s wall %8.2f s (x%d)  steps %8lld  |f err| %7.3f %%  "
          "zeta %6.3f %%  rms_rel %6.3f  %s\n",
          r.label.c_str(), r.cpu, r.wall, r.repeats, static_cast<long long>(r.steps), 100 * r.error,
          100 * f.sph.damping_ratio, f.vs_linear.rms_relative, r.status.c_str());
      rows[i] = std::move(r);
    });
  } else {
    const TraceCase trace =
        faltinsen_case(read_two_columns(a.data), a.mode == Mode::kFull    ? 10.0
                                                 : a.mode == Mode::kQuick ? 5.0
                                                                          : 1.5);
    error_name = "RMS elevation error / RMS measured";
    extra_names = "rms_error_m,rms_reference_m,peak_error_m,trough_error_m,max_density_deviation";
    title = "Faltinsen et al. 2000 (h = 0.6 m, T = 1.3 s): elevation error against run time";
    std::printf("# faltinsen, 0-%.1f s, gauge 0.05 m\n", trace.t1);
    parallel_for(int(configs.size()), a.jobs, [&](int i) {
      const Config& c = configs[i];
      const TraceFigures f = run_trace(c, trace, policy);
      Row r = row_of(c, f.run);
      if (f.run.ok()) r.error = f.vs_data.rms_relative;
      r.extra = {f.vs_data.rms, f.vs_data.rms_reference, f.vs_data.peak_error,
                 f.vs_data.trough_error, f.run.result.diagnostics.max_density_deviation};
      const std::lock_guard<std::mutex> lock(print);
      std::printf(
          "%-28s cpu %8.2f s wall %8.2f s (x%d)  steps %8lld  rms_rel %6.3f  "
          "peak err %+7.1f mm  %s %s\n",
          r.label.c_str(), r.cpu, r.wall, r.repeats, static_cast<long long>(r.steps), r.error,
          1e3 * f.vs_data.peak_error, r.status.c_str(), f.run.result.reason.c_str());
      rows[i] = std::move(r);
    });
  }
  // resumed and new rows in the order of the sweep table
  rows.insert(rows.end(), kept.begin(), kept.end());
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& x, const Row& y) {
    return std::find(order.begin(), order.end(), x.label) <
           std::find(order.begin(), order.end(), y.label);
  });
  // the front and the chart
  std::vector<CostError> points;
  const auto cost = [&](const Row& r) { return a.wall_clock ? r.wall : r.cpu; };
  for (const Row& r : rows) points.push_back({cost(r), r.error});
  const std::vector<std::size_t> front = pareto_front(points);
  std::vector<bool> on_front(rows.size(), false);
  for (std::size_t i : front) on_front[i] = true;
  std::ostringstream csv;
  csv << "case,label,options,cpu_s,wall_s,repeats,steps,particles,status,error,on_front,"
      << extra_names << "\n";
  std::vector<svg::ScatterPoint> sp;
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    csv << name << "," << r.label << ",\"" << r.options << "\"," << r.cpu << "," << r.wall << ","
        << r.repeats << "," << r.steps << "," << r.particles << "," << r.status << "," << r.error
        << "," << (on_front[i] ? 1 : 0);
    for (double v : r.extra) csv << "," << v;
    csv << "\n";
    sp.push_back({cost(r), r.error, r.label,
                  r.label == "paper" || r.label == "fast" || r.label == "accurate" ||
                      r.label == "potential_60x15"});
    xs.push_back(cost(r));
    ys.push_back(r.error);
  }
  std::printf("# Pareto front (by cost):");
  for (std::size_t i : front) std::printf(" %s", rows[i].label.c_str());
  std::printf("\n");
  const svg::Axis x_axis = svg::fit_axis(
      {&xs}, true, 0.15,
      a.wall_clock ? "wall time (s, median of repeats)"
                   : "CPU time of the run (s, median of repeats; = wall time on an idle core)");
  const svg::Axis y_axis = svg::fit_axis({&ys}, true, 0.15, error_name);
  const std::string note =
      std::string(
          "Each marker is one configuration (label: particles across, options; paper = "
          "60 across, spiky, beta 2, AB4, dt 5e-5 s in the paper tank). ") +
      (a.wall_clock ? "Wall time on a shared 2-core machine, one thread."
                    : "Cost = CPU time of the single-threaded run, which on the shared machine "
                      "varies far less than its wall time (both in the CSV).");
  const std::string csv_path = (std::filesystem::path(a.out) / ("speed_" + name + ".csv")).string();
  const std::string svg_path = (std::filesystem::path(a.out) / ("speed_" + name + ".svg")).string();
  write_file(csv_path, csv.str());
  write_file(svg_path, svg::scatter_chart(title, x_axis, y_axis, sp, front, note));
  std::printf("# wrote %s, %s\n", csv_path.c_str(), svg_path.c_str());
  return 0;
}

// ------------------------------------------------------------------------- violent

std::vector<Config> violent_sweep(Mode mode) {
  // nx30_wendland_beta3 is the fast preset without the density diffusion (as it was before this
  // chart); fast is the preset
  const Options base = all_of({wendland(), beta(3), symplectic(), auto_dt()});
  const Options fast = all_of({base, fourtakas()});
  const Options reference = all_of({base, fourtakas(), hydrostatic_ghosts(), local_sound_speed()});
  if (mode == Mode::kSmoke) return {{"fast", 12, 1, fast}, {"reference", 12, 1, reference}};
  if (mode == Mode::kQuick)
    return {{"nx30_wendland_beta3", 30, 1, base}, {"fast", 30, 1, fast},
            {"reference_nx30", 30, 1, reference}};
  return {
      // the presets of api/src/job.cpp
      {"paper", 60},
      {"fast", 30, 1, fast},
      {"accurate", 80, 1, all_of({wendland(), beta(4), symplectic(), auto_dt()})},
      // the Wendland C2 lattice at 30 across with the reference scheme's options, one at a time
      // and together
      {"nx30_wendland_beta3", 30, 1, base},
      {"nx30_wendland_beta3_molteni", 30, 1, all_of({base, delta_sph(0.1)})},
      {"nx30_wendland_beta3_ghosts", 30, 1, all_of({base, hydrostatic_ghosts()})},
      {"nx30_wendland_beta3_fourtakas_ghosts", 30, 1, all_of({base, fourtakas(), hydrostatic_ghosts()})},
      {"reference_nx30", 30, 1, reference},
      // smoothing length and resolution with the hydrostatic diffusion
      {"nx30_beta4_fourtakas", 30, 1, all_of({fast, beta(4)})},
      {"nx40_fourtakas", 40, 1, fast},
      {"nx40_beta4_fourtakas", 40, 1, all_of({fast, beta(4)})},
      {"nx60_fourtakas", 60, 1, fast},
      {"reference_nx60", 60, 1, reference},
  };
}

// The finest level of a bench_converge file: the ensemble means of the wall peaks and the base
// shear, with their standard errors.
struct ViolentReference {
  int particles_x = 0, members = 0;
  double left = 0.0, right = 0.0, force = 0.0;           // m, m, N/m
  double left_se = 0.0, right_se = 0.0, force_se = 0.0;  // standard errors
};

ViolentReference read_reference(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (absent or unreadable)");
  const nlohmann::json doc = nlohmann::json::parse(in);
  const nlohmann::json& finest = doc.at("cases").at("sine05").at("levels").back();
  ViolentReference r;
  r.particles_x = finest.at("particles_x").get<int>();
  r.members = finest.at("members").get<int>();
  r.left = finest.at("left").at("mean").get<double>();
  r.right = finest.at("right").at("mean").get<double>();
  r.force = finest.at("force").at("mean").get<double>();
  r.left_se = finest.at("left").at("standard_error").get<double>();
  r.right_se = finest.at("right").at("standard_error").get<double>();
  r.force_se = finest.at("force").at("standard_error").get<double>();
  return r;
}

int run_violent(const Args& a) {
  const ViolentReference ref = read_reference(a.reference);
  const int members = a.mode == Mode::kSmoke ? 2 : (a.mode == Mode::kQuick ? 4 : a.members);
  const double end = a.mode == Mode::kSmoke ? 1.0 : 10.0;  // s
  // the record of bench_converge's case sine05 (bench/support/violent_cases.hpp)
  const double record_dt = 0.005;
  std::vector<double> accel;
  for (int k = 0; k * record_dt <= end + 1e-12; ++k)
    accel.push_back(0.5 * std::sin(2.0 * M_PI * k * record_dt));
  const core::Accelerogram record = core::Accelerogram::uniform(record_dt, std::move(accel));
  core::OutputSpec output;
  output.probes = {{"left", 0.01}, {"right", 0.39}};
  const core::TankSpec tank;  // the paper's
  std::printf(
      "# violent: 0.5 sin(2 pi t) m/s^2, 0-%.0f s, paper tank; %d members per configuration; "
      "reference %s: %d across, %d members: left %.4f +- %.4f m, right %.4f +- %.4f m, max "
      "|base shear| %.1f +- %.1f N/m\n",
      end, members, a.reference.c_str(), ref.particles_x, ref.members, ref.left, ref.left_se,
      ref.right, ref.right_se, ref.force, ref.force_se);
  std::vector<Config> configs;
  for (const Config& c : violent_sweep(a.mode))
    if (a.only.empty() || std::find(a.only.begin(), a.only.end(), c.label) != a.only.end())
      configs.push_back(c);
  struct ViolentRow {
    Row row;
    double left = 0.0, right = 0.0, force = 0.0;  // ensemble means
    double left_sd = 0.0, right_sd = 0.0, force_sd = 0.0;
    double peak_error = 0.0, force_error = 0.0;   // relative, signed
    std::string verdict;
  };
  std::vector<ViolentRow> rows(configs.size());
  std::mutex print;
  // --resume: the ensemble means of a previous CSV of this case are kept and their errors taken
  // against this reference, so that a new reference does not need the sweep run again
  std::vector<std::vector<std::string>> resumed;
  if (!a.resume.empty()) {
    std::ifstream in(a.resume);
    if (!in) throw std::runtime_error(a.resume + ": cannot open (absent or unreadable)");
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      // violent,label,"options",cpu_s,wall_s,members,steps,particles,status,error,on_front,
      // force_error_abs,on_force_front,left_mean_m,left_sd_m,right_mean_m,right_sd_m,
      // force_mean_n_per_m,force_sd_n_per_m,peak_error,force_error
      const std::size_t q0 = line.find('"'), q1 = line.find('"', q0 + 1);
      if (q0 == std::string::npos || q1 == std::string::npos) continue;
      std::vector<std::string> f;
      std::istringstream head(line.substr(0, q0));
      for (std::string x; std::getline(head, x, ',');) f.push_back(x);
      f.push_back(line.substr(q0 + 1, q1 - q0 - 1));
      std::istringstream tail(line.substr(q1 + 2));
      for (std::string x; std::getline(tail, x, ',');) f.push_back(x);
      if (f.size() == 21) resumed.push_back(std::move(f));
    }
  }
  auto errors_of = [&](ViolentRow& v) {
    const double el = v.left / ref.left - 1.0, er = v.right / ref.right - 1.0;
    v.peak_error = std::abs(el) > std::abs(er) ? el : er;
    v.force_error = v.force / ref.force - 1.0;
    v.row.error = std::abs(v.peak_error);
  };
  parallel_for(int(configs.size()), a.jobs, [&](int i) {
    const Config& c = configs[i];
    const auto old = std::find_if(resumed.begin(), resumed.end(),
                                  [&](const std::vector<std::string>& f) { return f[1] == c.label; });
    if (old != resumed.end()) {
      const std::vector<std::string>& f = *old;
      ViolentRow v;
      v.row = {f[1], f[2], f[8], std::stod(f[4]), std::stod(f[3]), 1, std::stoi(f[7]),
               std::stoll(f[6]), std::numeric_limits<double>::quiet_NaN(), {}};
      v.left = std::stod(f[13]);
      v.left_sd = std::stod(f[14]);
      v.right = std::stod(f[15]);
      v.right_sd = std::stod(f[16]);
      v.force = std::stod(f[17]);
      v.force_sd = std::stod(f[18]);
      if (v.row.status == "succeeded") errors_of(v);
      v.row.extra = {v.left, v.left_sd, v.right, v.right_sd, v.force, v.force_sd, v.peak_error,
                     v.force_error};
      const std::lock_guard<std::mutex> lock(print);
      std::printf("%-24s (from %s) peak err %+6.1f %%  force err %+6.1f %%\n", c.label.c_str(),
                  a.resume.c_str(), 100 * v.peak_error, 100 * v.force_error);
      rows[i] = std::move(v);
      return;
    }
    const core::SimParams p = make_params(c, tank, record.info().pga);
    core::RunControl control;
    control.threads = 1;
    const double cpu0 = thread_cpu_seconds();
    const auto wall0 = std::chrono::steady_clock::now();
    const core::RunResult r =
        core::run_ensemble(p, record, output, core::EnsembleSpec{members, 1}, control);
    const double cpu = thread_cpu_seconds() - cpu0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    Timed t;
    t.params = p;
    t.result = r;
    t.cpu = cpu / members;
    t.wall = wall / members;
    ViolentRow v;
    v.row = row_of(c, t);
    v.row.steps = r.diagnostics.steps;
    if (r.status == core::RunStatus::kSucceeded && r.ensemble) {
      const core::EnsembleResult& e = *r.ensemble;
      v.left = e.probe_max[0].mean;
      v.right = e.probe_max[1].mean;
      v.force = e.force_max_abs.mean;
      v.left_sd = e.probe_max[0].sd;
      v.right_sd = e.probe_max[1].sd;
      v.force_sd = e.force_max_abs.sd;
      errors_of(v);
      v.verdict = r.quality ? r.quality->verdict : "";
    }
    v.row.extra = {v.left, v.left_sd, v.right, v.right_sd, v.force, v.force_sd, v.peak_error,
                   v.force_error};
    const std::lock_guard<std::mutex> lock(print);
    std::printf(
        "%-24s cpu/member %8.2f s  steps %7lld  left %.4f  right %.4f  force %6.1f  peak err "
        "%+6.1f %%  force err %+6.1f %%  %s %s\n",
        c.label.c_str(), v.row.cpu, static_cast<long long>(v.row.steps), v.left, v.right, v.force,
        100 * v.peak_error, 100 * v.force_error, v.row.status.c_str(), v.verdict.c_str());
    rows[i] = std::move(v);
  });
  std::ostringstream csv;
  csv.precision(17);  // --resume reads the means back: every digit
  csv << "case,label,options,cpu_s,wall_s,members,steps,particles,status,error,on_front,"
         "force_error_abs,on_force_front,left_mean_m,left_sd_m,right_mean_m,right_sd_m,"
         "force_mean_n_per_m,force_sd_n_per_m,peak_error,force_error\n";
  std::vector<CostError> peak_points, force_points;
  for (const ViolentRow& v : rows) {
    peak_points.push_back({v.row.cpu, v.row.error});
    force_points.push_back({v.row.cpu, v.row.status == "succeeded" ? std::abs(v.force_error)
                                                                   : std::nan("")});
  }
  const std::vector<std::size_t> peak_front = pareto_front(peak_points);
  const std::vector<std::size_t> force_front = pareto_front(force_points);
  auto on = [](const std::vector<std::size_t>& front, std::size_t i) {
    return std::find(front.begin(), front.end(), i) != front.end();
  };
  std::vector<svg::ScatterPoint> sp_peak, sp_force;
  std::vector<double> xs, y_peak, y_force;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ViolentRow& v = rows[i];
    csv << "violent," << v.row.label << ",\"" << v.row.options << "\"," << v.row.cpu << ","
        << v.row.wall << "," << members << "," << v.row.steps << "," << v.row.particles << ","
        << v.row.status << "," << v.row.error << "," << (on(peak_front, i) ? 1 : 0) << ","
        << force_points[i].error << "," << (on(force_front, i) ? 1 : 0);
    for (double x : v.row.extra) csv << "," << x;
    csv << "\n";
    const bool preset = v.row.label == "paper" || v.row.label == "fast" || v.row.label == "accurate";
    sp_peak.push_back({v.row.cpu, v.row.error, v.row.label, preset});
    sp_force.push_back({v.row.cpu, force_points[i].error, v.row.label, preset});
    xs.push_back(v.row.cpu);
    y_peak.push_back(v.row.error);
    y_force.push_back(force_points[i].error);
  }
  std::printf("# Pareto front, wall peaks (by cost):");
  for (std::size_t i : peak_front) std::printf(" %s", rows[i].row.label.c_str());
  std::printf("\n# Pareto front, base shear (by cost):");
  for (std::size_t i : force_front) std::printf(" %s", rows[i].row.label.c_str());
  std::printf("\n");
  const svg::Axis x_axis =
      svg::fit_axis({&xs}, true, 0.15, "CPU time of one member (s; = wall time on an idle core)");
  const std::string note =
      "Each marker is one configuration as an ensemble of " + std::to_string(members) +
      " members, against the " + std::to_string(ref.particles_x) +
      "-across reference of docs/convergence.md (paper = 60 across, spiky, beta 2, AB4).";
  const std::string base = (std::filesystem::path(a.out) / "speed_violent").string();
  write_file(base + ".csv", csv.str());
  write_file(base + ".svg",
             svg::scatter_chart("Violent sloshing (0.5 m/s^2 near resonance): error of the "
                                "ensemble-mean wall peak against run time",
                                x_axis, svg::fit_axis({&y_peak}, true, 0.15,
                                                      "|ensemble-mean peak / reference - 1|"),
                                sp_peak, peak_front, note));
  write_file(base + "_force.svg",
             svg::scatter_chart("Violent sloshing (0.5 m/s^2 near resonance): error of the "
                                "ensemble-mean max base shear against run time",
                                x_axis, svg::fit_axis({&y_force}, true, 0.15,
                                                      "|ensemble-mean max |F| / reference - 1|"),
                                sp_force, force_front, note));
  std::printf("# wrote %s.csv, %s.svg, %s_force.svg\n", base.c_str(), base.c_str(), base.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as runs finish, also in a log file
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(s + " needs a value");
      return argv[++i];
    };
    try {
      if (s == "--quick")
        a.mode = Mode::kQuick;
      else if (s == "--smoke")
        a.mode = Mode::kSmoke;
      else if (s == "--out")
        a.out = value();
      else if (s == "--data")
        a.data = value();
      else if (s == "--repeat")
        a.repeat = std::max(1, std::stoi(value()));
      else if (s == "--repeat-below")
        a.repeat_below = std::stod(value());
      else if (s == "--resume")
        a.resume = value();
      else if (s == "--members")
        a.members = std::clamp(std::stoi(value()), 2, 64);
      else if (s == "--reference")
        a.reference = value();
      else if (s == "--jobs")
        a.jobs = std::max(1, std::stoi(value()));
      else if (s == "--only") {
        std::istringstream labels(value());
        for (std::string l; std::getline(labels, l, ',');) a.only.push_back(l);
      } else if (s == "--clock") {
        const std::string c = value();
        if (c != "cpu" && c != "wall") throw std::invalid_argument("--clock takes cpu or wall");
        a.wall_clock = c == "wall";
      } else if (s == "-h" || s == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (s == "linear" || s == "faltinsen" || s == "all" || s == "violent")
        a.which = s;
      else
        throw std::invalid_argument("unknown argument " + s);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_speed_vs_accuracy: %s\n%s", e.what(), kUsage);
      return 2;
    }
  }
  try {
    std::filesystem::create_directories(a.out);
    if (a.which == "violent") return run_violent(a);
    if (a.which != "faltinsen") run_case(a, "linear");
    if (a.which != "linear") run_case(a, "faltinsen");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_speed_vs_accuracy: %s\n", e.what());
    return 1;
  }
  return 0;
}
