// Validation cases with numbers (issue 4, part 1), one command each:
//
//   bench_validate linear|faltinsen|bouscasse|paper|resolution [--quick|--smoke] [--out DIR]
//                  [--data FILE] [--record FILE.AT2] [--end S] [--repeat N] [--jobs N]
//                  [--nx N,N,...] [--families LABEL,...]
//
//   linear     free decay (frequency, damping) and off-resonance harmonic forcing against the
//              linear modal solution (THEORY.md section 1) at several resolutions, with the
//              observed orders of convergence of the frequency error and the RMS elevation error
//   faltinsen  Faltinsen et al. (2000) Fig. 7: RMS and peak elevation error at 0.05 m from the
//              left wall over 0-10 s, against the digitized data (--data)
//   bouscasse  Bouscasse et al. (2013) Series 5 (shallow water, bores): the same figures
//   paper      the seed paper's El Centro case (--record, scaled to 0.2457 g): peak sloshing
//              heights at the walls and their convergence with resolution against the finest
//              run, and the free surface at the paper's eight snapshot times as an SVG figure
//   resolution the error of the peak (forced) elevation against linear theory by kernel, beta
//              and resolution with the symplectic integrator and the automatic step: the table
//              behind "numerics": {"resolution": "auto"} (api/src/resolution.cpp), printed also
//              as its C++ rows
//
// Exit status: 0 when every claim of the case holds (each run succeeded; where the scheme is
// consistent, its error shrinks from the coarsest to the finest resolution), 3 when one failed
// (listed on stderr), 2 for a usage error, 1 when a case could not run (a missing file).
//
// Each prints its figures and writes CSV (and SVG) files to --out (default "."). --quick runs
// coarser and shorter variants (about a minute each), --smoke tiny ones that only check that the
// pipeline works (their figures mean nothing). --jobs N runs N of a case's runs at once (linear
// and paper), each on its own thread; the CPU times reported are each run's own thread's. --nx
// replaces the resolutions of the faltinsen, bouscasse and paper cases (paper numerics). Data and
// record paths are arguments; the defaults point at the project's shared reference folder and a
// missing file is reported by name.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/analysis.hpp"
#include "support/cases.hpp"
#include "support/svg.hpp"

using namespace slosh;
using namespace slosh::bench;

namespace {

enum class Mode { kFull, kQuick, kSmoke };

struct Args {
  std::string command;
  Mode mode = Mode::kFull;
  std::string out = ".";
  std::string data;  // reference data file (faltinsen, bouscasse)
  std::string record = std::string(SLOSH_SHARED_DIR) + "/data/ground_motions/I-ELC180.AT2";
  double end = 0.0;  // s, paper case span; 0 = the mode's default
  int repeat = 1;
  int jobs = 1;         // runs at once, one thread each (linear and paper cases)
  std::vector<int> nx;  // particles across replacing the resolutions of a case (not linear)
  std::vector<std::string> families;  // resolution case: the families to run (empty = all)
};

// The case's configurations, or paper-numerics ones at the resolutions of --nx.
std::vector<Config> resolutions(const Args& a, std::vector<Config> configs) {
  if (a.nx.empty()) return configs;
  std::vector<Config> out;
  for (int n : a.nx) out.emplace_back("nx" + std::to_string(n) + (n == 60 ? " (paper)" : ""), n);
  return out;
}

const char* kUsage =
    "usage: bench_validate linear|faltinsen|bouscasse|paper|resolution [--quick|--smoke]\n"
    "                      [--out DIR]\n"
    "                      [--data FILE] [--record FILE.AT2] [--end S] [--repeat N]\n"
    "                      [--jobs N] [--nx N,N,...] [--families LABEL,...]\n";

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// What a case asserts of its own figures (printed as "# claim ... ok|FAILED"); main exits 3
// when one failed. Two kinds: every run succeeded, and where the scheme is consistent, its
// error shrinks with resolution (the finest run's error below the coarsest's): a property of
// a convergent method, not a bound set on today's figures. --smoke checks only the first kind
// (its figures mean nothing).
std::vector<std::string> g_failed_claims;

void claim(bool holds, const std::string& what) {
  std::printf("# claim: %s: %s\n", what.c_str(), holds ? "ok" : "FAILED");
  if (!holds) g_failed_claims.push_back(what);
}

// The finest run's error below the coarsest's; errors in the order of the resolutions.
void claim_converges(const Args& a, const std::string& what, const std::vector<double>& errors) {
  if (a.mode == Mode::kSmoke || errors.size() < 2) return;
  claim(errors.back() < errors.front(),
        what + " shrinks with resolution (" + fmt("%.4g", errors.front()) + " coarsest, " +
            fmt("%.4g", errors.back()) + " finest)");
}

std::string path_in(const Args& a, const std::string& name) {
  return (std::filesystem::path(a.out) / name).string();
}

const char* status_of(const Timed& t) { return core::to_string(t.result.status); }

void print_orders(const char* what, const std::vector<double>& n, const std::vector<double>& e) {
  const std::vector<double> p = observed_orders(n, e);
  std::printf("  observed order of %s:", what);
  for (std::size_t k = 0; k < p.size(); ++k) std::printf("  %g->%g: %+.2f", n[k], n[k + 1], p[k]);
  std::printf("  (least squares over all: %+.2f)\n", fitted_order(n, e));
}

// ------------------------------------------------------------------------- linear

int run_linear_case(const Args& a) {
  // configurations: paper numerics at several resolutions, at the paper's beta = 2 and at 4
  struct Series {
    const char* name;
    std::vector<Config> decay, harmonic;
  };
  std::vector<Series> series;
  FreeDecaySetup decay;
  HarmonicSetup harmonic;
  if (a.mode == Mode::kFull) {
    series = {{"beta2",
               {{"nx30_b2", 30}, {"nx60_b2", 60}, {"nx120_b2", 120}},
               {{"nx30_b2", 30}, {"nx60_b2", 60}, {"nx120_b2", 120}}},
              {"beta4",
               {{"nx30_b4", 30, 1, beta(4)}, {"nx60_b4", 60, 1, beta(4)}},
               {{"nx30_b4", 30, 1, beta(4)}, {"nx60_b4", 60, 1, beta(4)}}}};
  } else if (a.mode == Mode::kQuick) {
    decay.duration = 3.5;
    harmonic.duration = 5.0;
    harmonic.cycles = 3.0;
    series = {{"beta2",
               {{"nx20_b2", 20}, {"nx30_b2", 30}, {"nx40_b2", 40}},
               {{"nx20_b2", 20}, {"nx30_b2", 30}, {"nx40_b2", 40}}},
              {"beta4",
               {{"nx20_b4", 20, 1, beta(4)}, {"nx30_b4", 30, 1, beta(4)}},
               {{"nx20_b4", 20, 1, beta(4)}, {"nx30_b4", 30, 1, beta(4)}}}};
  } else {
    decay.duration = 2.0;
    harmonic.duration = 2.5;
    harmonic.cycles = 1.0;
    series = {{"beta2", {{"nx12_b2", 12}, {"nx16_b2", 16}}, {{"nx12_b2", 12}, {"nx16_b2", 16}}}};
  }
  const RepeatPolicy once{a.repeat, 20.0};
  std::ostringstream csv;
  csv << "test,series,label,options,particles,steps,cpu_s,wall_s,status,f_hz,f1_hz,freq_error,"
         "damping_ratio,amplitude_ratio,phase_diff_rad,rms_error_m,rms_reference_m,"
         "rms_relative\n";
  std::vector<svg::LinePanel> panels;
  std::printf(
      "# linear regime, paper tank (L = 0.4 m, h = 0.1 m), against the linear modal "
      "solution (25 modes, damping %.3f %%)\n",
      100 * kReferenceDamping);
  std::printf(
      "# free decay: half-sine pulse %.2f m/s^2 over %.2f s, gauge L/6, %.1f s, window "
      "from %.1f s\n",
      decay.amplitude, decay.pulse, decay.duration, decay.t_start);
  // every run first, --jobs at a time; then the tables in order
  std::vector<std::pair<std::size_t, std::size_t>> decay_runs, harmonic_runs;  // (series, config)
  for (std::size_t k = 0; k < series.size(); ++k) {
    for (std::size_t c = 0; c < series[k].decay.size(); ++c) decay_runs.emplace_back(k, c);
    for (std::size_t c = 0; c < series[k].harmonic.size(); ++c) harmonic_runs.emplace_back(k, c);
  }
  std::vector<FreeDecayFigures> decay_results(decay_runs.size());
  std::vector<HarmonicFigures> harmonic_results(harmonic_runs.size());
  parallel_for(int(decay_runs.size() + harmonic_runs.size()), a.jobs, [&](int i) {
    if (std::size_t(i) < decay_runs.size()) {
      const auto [k, c] = decay_runs[i];
      decay_results[i] = run_free_decay(series[k].decay[c], decay, once);
    } else {
      const auto [k, c] = harmonic_runs[i - decay_runs.size()];
      harmonic_results[i - decay_runs.size()] = run_harmonic(series[k].harmonic[c], harmonic, once);
    }
  });
  std::size_t next_decay = 0, next_harmonic = 0;
  for (const Series& s : series) {
    std::printf("%-10s %6s %9s %8s %8s %9s %9s %8s %9s %8s  %s\n", "config", "nx", "dt_s", "cpu_s",
                "wall_s", "f_Hz", "f_err_%", "zeta_%", "rms_rel", "rms_mm", "status");
    std::vector<double> n, ef, er;
    svg::LinePanel panel;
    panel.title = std::string("free decay at L/6, ") + s.name;
    for (const Config& c : s.decay) {
      const FreeDecayFigures& f = decay_results[next_decay++];
      const core::SimParams& p = f.run.params;
      std::printf("%-10s %6d %9.3g %8.2f %8.2f %9.4f %+9.3f %8.3f %9.3f %8.3f  %s\n",
                  c.label.c_str(), p.nx, p.dt, f.run.cpu, f.run.wall, f.sph.frequency,
                  100 * f.frequency_error, 100 * f.sph.damping_ratio, f.vs_linear.rms_relative,
                  1e3 * f.vs_linear.rms, status_of(f.run));
      csv << "free_decay," << s.name << "," << c.label << ",\"" << describe(p) << "\","
          << p.particles << "," << f.run.result.diagnostics.steps << "," << f.run.cpu << ","
          << f.run.wall << "," << status_of(f.run) << "," << f.sph.frequency << "," << f.f1 << ","
          << f.frequency_error << "," << f.sph.damping_ratio << ",,," << f.vs_linear.rms << ","
          << f.vs_linear.rms_reference << "," << f.vs_linear.rms_relative << "\n";
      if (f.run.ok()) {
        n.push_back(p.nx);
        ef.push_back(std::abs(f.frequency_error));
        er.push_back(f.vs_linear.rms_relative);
      }
      if (panel.series.empty()) panel.series.push_back({"linear", f.t, f.eta_linear, false, "5,3"});
      panel.series.push_back({c.label, f.t, f.eta, false, ""});
    }
    print_orders("|frequency error|", n, ef);
    print_orders("RMS elevation error (relative)", n, er);
    claim(n.size() == s.decay.size(), std::string("every free decay of ") + s.name + " succeeded");
    claim_converges(a, std::string("free decay, ") + s.name + ": |frequency error|", ef);
    std::vector<const std::vector<double>*> ys;
    for (const auto& ser : panel.series) ys.push_back(&ser.y);
    panel.x = {0.0, decay.duration, false, "t (s)"};
    panel.y = svg::fit_axis(ys, false, 0.05, "elevation (m)");
    panels.push_back(panel);
  }
  std::printf(
      "# harmonic: a_g = %.2f m/s^2 sin(2 pi %.2f f1 t) with a 2-period ramp, %.1f s, "
      "gauge %.3f m, last %.0f periods\n",
      harmonic.amplitude, harmonic.ratio, harmonic.duration, harmonic.gauge, harmonic.cycles);
  for (const Series& s : series) {
    std::printf("%-10s %6s %9s %8s %8s %10s %10s %9s %8s  %s\n", "config", "nx", "dt_s", "cpu_s",
                "wall_s", "amp_ratio", "phase_rad", "rms_rel", "rms_mm", "status");
    std::vector<double> n, ea, er;
    for (const Config& c : s.harmonic) {
      const HarmonicFigures& h = harmonic_results[next_harmonic++];
      const core::SimParams& p = h.run.params;
      std::printf("%-10s %6d %9.3g %8.2f %8.2f %10.3f %+10.3f %9.3f %8.3f  %s\n", c.label.c_str(),
                  p.nx, p.dt, h.run.cpu, h.run.wall, h.amplitude_ratio, h.phase_difference,
                  h.vs_linear.rms_relative, 1e3 * h.vs_linear.rms, status_of(h.run));
      csv << "harmonic," << s.name << "," << c.label << ",\"" << describe(p) << "\"," << p.particles
          << "," << h.run.result.diagnostics.steps << "," << h.run.cpu << "," << h.run.wall << ","
          << status_of(h.run) << ",,,,," << h.amplitude_ratio << "," << h.phase_difference << ","
          << h.vs_linear.rms << "," << h.vs_linear.rms_reference << "," << h.vs_linear.rms_relative
          << "\n";
      if (h.run.ok()) {
        n.push_back(p.nx);
        ea.push_back(std::abs(1.0 - h.amplitude_ratio));
        er.push_back(h.vs_linear.rms_relative);
      }
    }
    print_orders("|1 - amplitude ratio|", n, ea);
    print_orders("RMS elevation error (relative)", n, er);
    claim(n.size() == s.harmonic.size(), std::string("every harmonic run of ") + s.name + " succeeded");
    claim_converges(a, std::string("harmonic, ") + s.name + ": |1 - amplitude ratio|", ea);
  }
  write_file(path_in(a, "validate_linear.csv"), csv.str());
  write_file(
      path_in(a, "validate_linear.svg"),
      svg::panel_grid(panels, 1, 760, 260,
                      "Free decay in the paper tank: SPH against the linear modal solution"));
  std::printf("# wrote %s, %s\n", path_in(a, "validate_linear.csv").c_str(),
              path_in(a, "validate_linear.svg").c_str());
  return 0;
}

// The measurements behind "resolution": "auto": the off-resonance harmonic case of
// run_linear_case (the amplitude of the forced response is the peak elevation of a steady
// sloshing), for each kernel and beta the table covers, with the numerics the presets use (the
// symplectic integrator, the automatic step; Wendland C2 settled 0.5 s).
int run_resolution_case(const Args& a) {
  struct Family {
    const char* label;   // for --families
    const char* kernel;  // as in api/src/resolution.cpp
    double beta;
    bool fourtakas;      // with the hydrostatic density diffusion, delta 0.1 (Fourtakas et al. 2019)
    Options options;
  };
  const Options symplectic_auto = all_of({symplectic(), auto_dt()});
  const Options fourtakas = [](core::NumericsSpec& n) {
    n.density_diffusion = 0.1;
    n.diffusion_form = core::DiffusionForm::kFourtakas;
  };
  std::vector<Family> families = {
      {"spiky_beta2", "kSpiky", 2.0, false, symplectic_auto},
      {"spiky_beta4", "kSpiky", 4.0, false, all_of({beta(4), symplectic_auto})},
      {"wendland_beta3", "kWendlandC2", 3.0, false, all_of({wendland(), beta(3), symplectic_auto})},
      {"wendland_beta4", "kWendlandC2", 4.0, false, all_of({wendland(), beta(4), symplectic_auto})},
      {"wendland_beta3_fourtakas", "kWendlandC2", 3.0, true,
       all_of({wendland(), beta(3), symplectic_auto, fourtakas})},
  };
  if (!a.families.empty())
    std::erase_if(families, [&](const Family& f) {
      return std::find(a.families.begin(), a.families.end(), f.label) == a.families.end();
    });
  std::vector<int> ladder = {20, 30, 40, 60, 80, 120};
  HarmonicSetup harmonic;
  if (a.mode == Mode::kQuick) ladder = {20, 30, 40};
  if (a.mode == Mode::kSmoke) {
    ladder = {12, 16};
    harmonic.duration = 2.5;
    harmonic.cycles = 1.0;
  }
  if (!a.nx.empty()) ladder = a.nx;
  std::vector<std::pair<std::size_t, int>> runs;  // (family, particles across)
  for (std::size_t f = 0; f < families.size(); ++f)
    for (int n : ladder) runs.emplace_back(f, n);
  std::vector<HarmonicFigures> results(runs.size());
  const RepeatPolicy once{a.repeat, 20.0};
  parallel_for(int(runs.size()), a.jobs, [&](int i) {
    const auto [f, n] = runs[i];
    results[i] = run_harmonic(Config("nx" + std::to_string(n), n, 1.0, families[f].options),
                              harmonic, once);
  });
  std::printf(
      "# peak (forced) elevation against linear theory: a_g = %.2f m/s^2 sin(2 pi %.2f f1 t), "
      "%.1f s, gauge %.3f m, last %.0f periods; symplectic, dt auto\n",
      harmonic.amplitude, harmonic.ratio, harmonic.duration, harmonic.gauge, harmonic.cycles);
  std::printf("%-26s %5s %5s %9s %8s %8s %10s %9s  %s\n", "family", "beta", "nx", "dt_s", "cpu_s",
              "wall_s", "amp_ratio", "error", "status");
  std::ostringstream csv, rows;
  csv << "family,kernel,beta,particles_x,particles,steps,dt_s,cpu_s,wall_s,status,amplitude_ratio,"
         "error,phase_diff_rad\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Family& fam = families[runs[i].first];
    const HarmonicFigures& h = results[i];
    const core::SimParams& p = h.run.params;
    const double error = std::abs(1.0 - h.amplitude_ratio);
    std::printf("%-26s %5.1f %5d %9.3g %8.2f %8.2f %10.4f %9.4f  %s\n", fam.label, fam.beta, p.nx,
                p.dt, h.run.cpu, h.run.wall, h.amplitude_ratio, error, status_of(h.run));
    csv << fam.label << "," << fam.kernel << "," << fam.beta << "," << p.nx << "," << p.particles << ","
        << h.run.result.diagnostics.steps << "," << p.dt << "," << h.run.cpu << "," << h.run.wall
        << "," << status_of(h.run) << "," << h.amplitude_ratio << "," << error << ","
        << h.phase_difference << "\n";
    if (h.run.ok()) {
      char row[128];
      std::snprintf(row, sizeof row, "    {core::KernelType::%s, %.1f, %s, %d, %.4f},\n",
                    fam.kernel, fam.beta, fam.fourtakas ? "true" : "false", p.nx, error);
      rows << row;
    }
  }
  std::printf("# rows for api/src/resolution.cpp:\n%s", rows.str().c_str());
  for (std::size_t f = 0; f < families.size(); ++f) {
    std::vector<double> errors;
    bool all = true;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (runs[i].first != f) continue;
      all = all && results[i].run.ok();
      if (results[i].run.ok()) errors.push_back(std::abs(1.0 - results[i].amplitude_ratio));
    }
    const std::string family = families[f].label;
    claim(all, "every run of " + family + " succeeded");
    claim_converges(a, family + ": |1 - amplitude ratio|", errors);
  }
  write_file(path_in(a, "validate_resolution.csv"), csv.str());
  std::printf("# wrote %s\n", path_in(a, "validate_resolution.csv").c_str());
  return 0;
}

// ------------------------------------------------------------------------- experiments

// An experiment against the SPH configurations. Against an experiment the error need not shrink
// with resolution: a convergent scheme converges to its model's solution, and where the
// experiment departs from that (Faltinsen's data lie 25 % below every model from the first
// half-cycle, docs/potential.md section 4) a finer run may well lie farther from the data. So
// the convergence claim is made against a converged model where one holds for the whole
// window (`model`, with `coarser` the next grid down, whose difference from it is the model's
// own uncertainty), and the errors against the data are reported only.
int run_experiment(const Args& a, const TraceCase& trace, const std::vector<Config>& configs,
                   const Config* model = nullptr, const Config* coarser = nullptr) {
  std::printf(
      "# %s: tank L = %g m, H = %g m, h = %g m; %s; gauge %.3f m from the left wall; "
      "compared over %.2f-%.2f s (%zu digitized points)\n",
      trace.name.c_str(), trace.tank.length, trace.tank.height, trace.tank.fill_height,
      trace.forcing.c_str(), trace.gauge, trace.t0, trace.t1, trace.data.x.size());
  std::printf("%-10s %6s %6s %9s %8s %9s %9s %9s %9s %9s  %s\n", "config", "nx", "ny", "dt_s",
              "cpu_s", "rms_mm", "rms_rel", "max_mm", "peak_err", "trough_er", "status");
  std::ostringstream csv, series_csv;
  csv << "case,label,options,particles,steps,cpu_s,wall_s,status,rms_error_m,rms_reference_m,"
         "rms_relative,max_computed_m,max_reference_m,peak_error_m,min_computed_m,"
         "min_reference_m,trough_error_m,max_density_deviation\n";
  series_csv << "label,t_s,eta_m\n";
  const auto row = [&](const std::string& label, const std::string& options, int particles,
                       std::int64_t steps, double cpu, double wall, const std::string& status,
                       const TraceError& e, double deviation) {
    csv << trace.name << "," << label << ",\"" << options << "\"," << particles << "," << steps
        << "," << cpu << "," << wall << "," << status << "," << e.rms << "," << e.rms_reference
        << "," << e.rms_relative << "," << e.max_computed << "," << e.max_reference << ","
        << e.peak_error << "," << e.min_computed << "," << e.min_reference << "," << e.trough_error
        << "," << deviation << "\n";
  };
  svg::LinePanel panel;
  panel.title = trace.name + ": elevation at " + fmt("%.2f", trace.gauge) + " m from the left wall";
  panel.series.push_back({"experiment (digitized)", trace.data.x, trace.data.y, true, ""});
  const TraceFigures lin = linear_trace(trace);
  std::printf("%-10s %6s %6s %9s %8s %9.2f %9.3f %9.2f %+9.2f %+9.2f  %s\n", "linear", "-", "-",
              "-", "-", 1e3 * lin.vs_data.rms, lin.vs_data.rms_relative,
              1e3 * lin.vs_data.max_computed, 1e3 * lin.vs_data.peak_error,
              1e3 * lin.vs_data.trough_error, "modal, 25 modes");
  row("linear", "linear modal model, 25 modes, damping 0.00113", 0, 0, 0.0, 0.0, "succeeded",
      lin.vs_data, 0.0);
  panel.series.push_back({"linear modal", lin.t, lin.eta, false, "5,3"});
  TraceFigures reference;
  if (model) {
    reference = run_trace(*model, trace, {1, 0.0});
    claim(reference.run.ok(), "the reference model " + model->label + " ran the whole window");
    if (coarser) {
      const TraceFigures c = run_trace(*coarser, trace, {1, 0.0});
      if (reference.run.ok() && c.run.ok()) {
        const TraceError own = compare_traces(c.t, c.eta, reference.t, reference.eta, trace.t0, trace.t1);
        std::printf("# reference: %s; its own uncertainty, the RMS difference of %s from it: %.4f of "
                    "its RMS (%.2f mm)\n",
                    model->label.c_str(), coarser->label.c_str(), own.rms_relative, 1e3 * own.rms);
      }
    }
  }
  std::vector<double> model_errors;
  bool all = true;
  for (const Config& c : configs) {
    const TraceFigures f = run_trace(c, trace, {a.repeat, 20.0});
    all = all && f.run.ok();
    if (f.run.ok() && model && reference.run.ok()) {
      const TraceError e = compare_traces(f.t, f.eta, reference.t, reference.eta, trace.t0, trace.t1);
      model_errors.push_back(e.rms_relative);
      std::printf("# %s against the reference model %s: RMS difference %.4f of its RMS (%.2f mm)\n",
                  c.label.c_str(), model->label.c_str(), e.rms_relative, 1e3 * e.rms);
    }
    const core::SimParams& p = f.run.params;
    std::printf("%-10s %6d %6d %9.3g %8.2f %9.2f %9.3f %9.2f %+9.2f %+9.2f  %s%s%s\n",
                c.label.c_str(), p.nx, p.ny, p.dt, f.run.cpu, 1e3 * f.vs_data.rms,
                f.vs_data.rms_relative, 1e3 * f.vs_data.max_computed, 1e3 * f.vs_data.peak_error,
                1e3 * f.vs_data.trough_error, status_of(f.run), f.run.ok() ? "" : ": ",
                f.run.result.reason.c_str());
    row(c.label, describe(p), p.particles, f.run.result.diagnostics.steps, f.run.cpu, f.run.wall,
        status_of(f.run), f.vs_data, f.run.result.diagnostics.max_density_deviation);
    for (std::size_t i = 0; i < f.t.size(); ++i)
      series_csv << c.label << "," << f.t[i] << "," << f.eta[i] << "\n";
    panel.series.push_back({c.label, f.t, f.eta, false, ""});
  }
  std::printf(
      "(elevations in mm; peak_err = max computed - max measured over the window, "
      "trough_er the same for the minimum)\n");
  claim(all, "every run of " + trace.name + " succeeded");
  if (model)
    claim_converges(a, trace.name + ": RMS difference from the reference model " + model->label,
                    model_errors);
  for (std::size_t i = 0; i < trace.data.x.size(); ++i)
    series_csv << "experiment," << trace.data.x[i] << "," << trace.data.y[i] << "\n";
  std::vector<const std::vector<double>*> ys;
  for (const auto& s : panel.series) ys.push_back(&s.y);
  const double shown0 = trace.t0 > 0 ? trace.t0 - 0.5 : 0.0;
  panel.x = {shown0, trace.t1, false, "t (s)"};
  panel.y = svg::fit_axis(ys, false, 0.05, "elevation (m)");
  write_file(path_in(a, "validate_" + a.command + ".csv"), csv.str());
  write_file(path_in(a, "validate_" + a.command + "_series.csv"), series_csv.str());
  write_file(path_in(a, "validate_" + a.command + ".svg"), svg::panel_grid({panel}, 1, 900, 320));
  std::printf("# wrote %s, %s, %s\n", path_in(a, "validate_" + a.command + ".csv").c_str(),
              path_in(a, "validate_" + a.command + "_series.csv").c_str(),
              path_in(a, "validate_" + a.command + ".svg").c_str());
  return 0;
}

// the project's reference data, in ../shared beside the project
std::string default_data(const std::string& file) {
  return std::string(SLOSH_SHARED_DIR) + "/data/validation/" + file;
}

int run_faltinsen(const Args& a) {
  TwoColumns data =
      read_two_columns(a.data.empty() ? default_data("faltinsen2000_fig7_digitized.csv") : a.data);
  std::vector<Config> configs;
  double duration = 10.0;
  if (a.mode == Mode::kFull)
    configs = {{"nx40", 40}, {"nx60", 60}, {"nx90", 90}};
  else if (a.mode == Mode::kQuick)
    configs = {{"nx30", 30}, {"nx40", 40}};
  else {
    configs = {{"nx16", 16}};
    duration = 2.0;
  }
  // the potential-flow model holds over the whole window here (no overturning, docs/potential.md
  // section 4); on 80 x 20 cells its frequency error is 0.023 % (docs/accuracy.md section 5)
  const Config model = potential_config("potential80x20", a.mode == Mode::kSmoke ? 20 : 80);
  const Config coarser = potential_config("potential60x15", a.mode == Mode::kSmoke ? 16 : 60);
  return run_experiment(a, faltinsen_case(std::move(data), duration), resolutions(a, configs),
                        &model, &coarser);
}

int run_bouscasse(const Args& a) {
  TwoColumns data = read_two_columns(
      a.data.empty() ? default_data("bouscasse2013_series5_fig19_digitized.csv") : a.data);
  std::vector<Config> configs;
  TraceCase trace = bouscasse_case(std::move(data));
  if (a.mode == Mode::kFull)
    configs = {{"nx67", 67}, {"nx100", 100}, {"nx200", 200}};
  else if (a.mode == Mode::kQuick)
    configs = {{"nx67", 67}, {"nx100", 100}};
  else {
    configs = {{"nx34", 34}};
    trace.record = trace.record.window(0.0, 2.0);
  }
  return run_experiment(a, trace, resolutions(a, configs));
}

// ------------------------------------------------------------------------- paper case

int run_paper_case(const Args& a) {
  const core::Accelerogram record = load_scaled_record(a.record, 0.2457);
  std::vector<Config> configs;
  double end = 30.0;  // s: past the last snapshot (29.26 s) and the strong motion
  if (a.mode == Mode::kFull)
    configs = {{"nx30", 30}, {"nx45", 45}, {"nx60 (paper)", 60}, {"nx90", 90}};
  else if (a.mode == Mode::kQuick) {
    configs = {{"nx20", 20}, {"nx30", 30}};
    end = 30.0;
  } else {
    configs = {{"nx12", 12}};
    end = 24.3;
  }
  if (a.end > 0.0) end = a.end;
  configs = resolutions(a, configs);
  std::printf(
      "# paper case: %s scaled to 0.2457 g, 0-%.1f s, paper numerics (beta 2, spiky, "
      "AB4) with dt = 5e-5 s x 60/nx; gauges at 0.01 m and 0.39 m\n",
      a.record.c_str(), end);
  std::printf("%-13s %6s %9s %8s %10s %8s %10s %8s %8s %8s  %s\n", "config", "nx", "dt_s", "cpu_s",
              "left_max_m", "t_s", "right_max_m", "t_s", "rho_dev", "bounces", "status");
  std::vector<PaperFigures> runs(configs.size());
  parallel_for(int(configs.size()), a.jobs, [&](int i) {
    runs[i] = run_paper(configs[i], record, end, {a.repeat, 20.0});
  });
  for (std::size_t k = 0; k < configs.size(); ++k) {
    const Config& c = configs[k];
    const PaperFigures& f = runs[k];
    const core::SimParams& p = f.run.params;
    std::printf("%-13s %6d %9.3g %8.1f %10.4f %8.2f %10.4f %8.2f %8.3f %8lld  %s%s%s\n",
                c.label.c_str(), p.nx, p.dt, f.run.cpu, f.left.max, f.left.t_max, f.right.max,
                f.right.t_max, f.run.result.diagnostics.max_density_deviation,
                static_cast<long long>(f.run.result.diagnostics.bounce_events), status_of(f.run),
                f.run.ok() ? "" : ": ", f.run.result.reason.c_str());
  }
  // convergence against the finest run
  const PaperFigures& finest = runs.back();
  std::printf("# against the finest run (%s): relative difference of the wall peaks\n",
              configs.back().label.c_str());
  std::ostringstream csv;
  csv << "label,options,particles,steps,cpu_s,wall_s,status,end_s,left_max_m,left_t_s,left_min_m,"
         "right_max_m,right_t_s,right_min_m,left_diff_vs_finest,right_diff_vs_finest,"
         "max_density_deviation,bounce_events\n";
  std::vector<double> n, el, er;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const PaperFigures& f = runs[k];
    const double dl = f.left.max / finest.left.max - 1.0;
    const double dr = f.right.max / finest.right.max - 1.0;
    std::printf("  %-13s left %+7.1f %%  right %+7.1f %%\n", configs[k].label.c_str(), 100 * dl,
                100 * dr);
    csv << configs[k].label << ",\"" << describe(f.run.params) << "\"," << f.run.params.particles
        << "," << f.run.result.diagnostics.steps << "," << f.run.cpu << "," << f.run.wall << ","
        << status_of(f.run) << "," << f.run.result.end_time << "," << f.left.max << ","
        << f.left.t_max << "," << f.left.min << "," << f.right.max << "," << f.right.t_max << ","
        << f.right.min << "," << dl << "," << dr << ","
        << f.run.result.diagnostics.max_density_deviation << ","
        << f.run.result.diagnostics.bounce_events << "\n";
    if (k + 1 < runs.size()) {
      n.push_back(f.run.params.nx);
      el.push_back(std::abs(dl));
      er.push_back(std::abs(dr));
    }
  }
  bool all = true;
  for (const PaperFigures& f : runs) all = all && f.run.ok();
  // no convergence claim: the case is chaotic, and its peaks are not monotone in resolution
  // (docs/accuracy.md, docs/convergence.md)
  claim(all, "every run of the paper case succeeded");
  if (n.size() >= 2) {
    print_orders("left peak difference from the finest", n, el);
    print_orders("right peak difference from the finest", n, er);
  }
  // the free surface at the snapshot times, every resolution in each panel
  std::vector<svg::LinePanel> panels;
  std::ostringstream surf;
  surf << "label,t_s,x_m,y_m\n";
  const core::TankSpec tank;
  for (std::size_t i = 0; i < kPaperSnapshotTimes.size(); ++i) {
    if (kPaperSnapshotTimes[i] > end) break;
    svg::LinePanel panel;
    panel.title = "t = " + fmt("%.3f", kPaperSnapshotTimes[i]) + " s";
    panel.x = {0.0, tank.length, false, "x (m)"};
    panel.y = {0.0, tank.height, false, "y (m)"};
    panel.legend = i == 0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto& snaps = runs[k].run.result.snapshots;
      if (i >= snaps.size()) continue;
      svg::Series s;
      s.name = configs[k].label;
      for (const core::Vec2& v : snaps[i].surface) {
        s.x.push_back(v.x);
        s.y.push_back(v.y);
        surf << configs[k].label << "," << snaps[i].t << "," << v.x << "," << v.y << "\n";
      }
      panel.series.push_back(std::move(s));
    }
    panel.series.push_back(
        {"still level", {0.0, tank.length}, {tank.fill_height, tank.fill_height}, false, "2,3"});
    panels.push_back(std::move(panel));
  }
  write_file(path_in(a, "validate_paper.csv"), csv.str());
  write_file(path_in(a, "validate_paper_surfaces.csv"), surf.str());
  write_file(path_in(a, "validate_paper_snapshots.svg"),
             svg::panel_grid(panels, 4, 220, 220,
                             "El Centro I-ELC180 at 0.2457 g: free surface (seed eq. 19) at the "
                             "seed paper's Figure 6 times"));
  std::printf("# wrote %s, %s, %s\n", path_in(a, "validate_paper.csv").c_str(),
              path_in(a, "validate_paper_surfaces.csv").c_str(),
              path_in(a, "validate_paper_snapshots.svg").c_str());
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
      else if (s == "--record")
        a.record = value();
      else if (s == "--end")
        a.end = std::stod(value());
      else if (s == "--repeat")
        a.repeat = std::max(1, std::stoi(value()));
      else if (s == "--nx") {
        std::istringstream list(value());
        for (std::string n; std::getline(list, n, ',');) a.nx.push_back(std::max(4, std::stoi(n)));
      } else if (s == "--families") {
        std::istringstream list(value());
        for (std::string f; std::getline(list, f, ',');) a.families.push_back(f);
      } else if (s == "--jobs")
        a.jobs = std::max(1, std::stoi(value()));
      else if (s == "-h" || s == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (a.command.empty() && s[0] != '-')
        a.command = s;
      else
        throw std::invalid_argument("unknown argument " + s);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_validate: %s\n%s", e.what(), kUsage);
      return 2;
    }
  }
  try {
    std::filesystem::create_directories(a.out);
    int code = -1;
    if (a.command == "linear") code = run_linear_case(a);
    if (a.command == "faltinsen") code = run_faltinsen(a);
    if (a.command == "bouscasse") code = run_bouscasse(a);
    if (a.command == "paper") code = run_paper_case(a);
    if (a.command == "resolution") code = run_resolution_case(a);
    if (code >= 0) {
      if (code != 0 || g_failed_claims.empty()) return code;
      std::fprintf(stderr, "bench_validate: %zu claim(s) failed:\n", g_failed_claims.size());
      for (const std::string& c : g_failed_claims) std::fprintf(stderr, "  %s\n", c.c_str());
      return 3;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_validate: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "bench_validate: %s\n%s",
               a.command.empty() ? "no case given" : ("unknown case " + a.command).c_str(), kUsage);
  return 2;
}
