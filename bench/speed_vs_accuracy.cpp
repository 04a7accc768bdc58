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
};

const char* kUsage =
    "usage: bench_speed_vs_accuracy [linear|faltinsen|all] [--quick|--smoke] [--out DIR]\n"
    "                               [--data FILE] [--repeat N] [--repeat-below S]\n"
    "                               [--clock cpu|wall] [--only LABEL,LABEL...] [--jobs N]\n"
    "                               [--resume PREVIOUS.csv]\n";

// The sweeps: one configuration per line. "paper" is the seed paper's numerics (60 across,
// spiky kernel, beta 2, AB4 + Crank-Nicolson, dt = 5e-5 s in the paper's tank, the same
// c0 dt / dx elsewhere).
std::vector<Config> sweep(Mode mode) {
  const Options symplectic_auto = all_of({symplectic(), auto_dt()});
  if (mode == Mode::kSmoke)
    return {{"paper", 12}, {"nx16", 16}, {"nx12_wendland", 12, 1, wendland(0.1)}};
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
      // the presets of api/src/job.cpp, and a neighbour of the fast one
      {"fast", 30, 1, all_of({wendland(), beta(3), symplectic_auto})},
      {"nx30_wendland_beta4_symplectic_auto", 30, 1,
       all_of({wendland(), beta(4), symplectic_auto})},
      {"accurate", 80, 1, all_of({wendland(), beta(4), symplectic_auto})},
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
          describe(run.params),
          core::to_string(run.result.status),
          run.wall,
          run.cpu,
          run.repeats,
          run.params.particles,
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
                  r.label == "paper" || r.label == "fast" || r.label == "accurate"});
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
      } else if (s == "linear" || s == "faltinsen" || s == "all")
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
    if (a.which != "faltinsen") run_case(a, "linear");
    if (a.which != "linear") run_case(a, "faltinsen");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_speed_vs_accuracy: %s\n", e.what());
    return 1;
  }
  return 0;
}
