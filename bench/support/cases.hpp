#pragma once
// The validation cases shared by bench_validate and bench_speed_vs_accuracy: numerical
// configurations (one line each), timed runs, and the cases themselves (linear free decay and
// harmonic forcing in the paper's tank, Faltinsen et al. 2000, Bouscasse et al. 2013 Series 5,
// and the paper's El Centro case), each returning its error figures.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "analysis.hpp"
#include "slosh/core/accelerogram.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/result.hpp"

namespace slosh::bench {

/// A change of the numerics beyond resolution and time step; empty = the paper's numerics.
using Options = std::function<void(core::NumericsSpec&)>;

/// One numerical configuration, written as one line of a table, e.g.
/// {"beta4", 60, 1.0, beta(4)}. The time step is dt_factor times paper_dt() (the paper's 5e-5 s
/// scaled with dx and 1/c0, so the same c0 dt/dx as the paper at every resolution, any beta).
struct Config {
  std::string label;
  int particles_x = 60;    // particles across the tank length
  double dt_factor = 1.0;  // dt / paper_dt()
  Options options;
  // > 0: not SPH but the fully nonlinear potential-flow model (docs/potential.md) on
  // potential_cells_x x potential_cells_x / 4 cells, its default time step and laminar damping
  int potential_cells_x = 0;

  Config(std::string label_, int particles_x_ = 60, double dt_factor_ = 1.0, Options options_ = {})
      : label(std::move(label_)),
        particles_x(particles_x_),
        dt_factor(dt_factor_),
        options(std::move(options_)) {}
};

/// The potential-flow model on cells_x x cells_x / 4 cells, as a configuration of the sweeps.
Config potential_config(std::string label, int cells_x);

Options beta(double b);                        // h = b max(dx, dy)
Options wendland(double settle_time = 0.5);    // Wendland C2, settled at rest for settle_time s
Options delta_sph(double delta = 0.1);         // Molteni & Colagrossi (2009) density diffusion
Options symplectic();                          // kick-drift-kick velocity Verlet
Options auto_dt(double safety = 1.0);          // time step from the stability criteria
Options all_of(std::vector<Options> options);  // applied in order

/// The paper's dt (5e-5 s at L/60 in its tank, seed section 3.3) scaled with dx and with 1/c0
/// (c0 = sqrt(200 g h_l), seed eq. 13): the same c0 dt / dx = 0.105 for any tank and resolution.
double paper_dt(const core::TankSpec& tank, int particles_x);

/// The derived parameters of a configuration in a tank; peak_ground_acceleration (m/s^2) enters
/// the automatic time step.
core::SimParams make_params(const Config& config, const core::TankSpec& tank,
                            double peak_ground_acceleration);

/// The effective options of a run in one line ("nx=60 ny=15 beta=2 ..."), for CSV files.
std::string describe(const core::SimParams& params);

/// How often a run is repeated for its times: runs whose first CPU time is below below_seconds
/// are repeated `repeats` times in total and the median times kept (a run is deterministic, so the
/// figures are the same; only the time varies on a shared machine).
/// CPU time of the calling thread, s (POSIX CLOCK_THREAD_CPUTIME_ID): run_sph with one thread
/// runs entirely on it, so runs on parallel threads (parallel_for) are timed apart.
double thread_cpu_seconds();

struct RepeatPolicy {
  int repeats = 1;
  double below_seconds = 20.0;
};

/// A run with its parameters and times. On a shared machine the wall time of a run depends on
/// the other jobs; the CPU time of the calling thread (run_sph runs on it alone) is what the run
/// would take on an idle core, and varies far less.
struct Timed {
  core::SimParams params;       // SPH runs
  std::string description;      // potential-flow runs: their settings in one line
  int points = 0;               // potential-flow runs: grid nodes
  core::RunResult result;
  double wall = 0.0;  // s, median over the repeats (steady clock around run_sph)
  double cpu = 0.0;   // s, median over the repeats (CPU time of the thread around run_sph)
  int repeats = 1;
  bool ok() const { return result.status == core::RunStatus::kSucceeded; }
};
Timed run_timed(const core::SimParams& params, const core::Accelerogram& record,
                const core::OutputSpec& output, const RepeatPolicy& policy);

/// A configuration in a tank timed as run_timed(): SPH with make_params(), or the potential-flow
/// model where the configuration says so.
Timed run_config(const Config& config, const core::TankSpec& tank, const core::Accelerogram& record,
                 const core::OutputSpec& output, const RepeatPolicy& policy);

/// Calls body(i) for i in [0, count) on `jobs` threads (the caller's included), each index once.
/// body must be safe to call concurrently; runs are (one SimState each, no shared state).
void parallel_for(int count, int jobs, const std::function<void(int)>& body);

/// Damping ratio of the linear references (THEORY.md section 4: laminar boundary layers of a
/// 2-D tank with a clean surface, L = 0.4 m, h = 0.1 m, mode 1: 0.113 %).
inline constexpr double kReferenceDamping = 0.00113;

// ---- linear regime, the paper's tank (THEORY.md section 1)

/// Free decay after a half-sine pulse a_g = A sin(pi t / pulse) (pulse = half the first period),
/// gauge at L/6 (the node of mode 3).
struct FreeDecaySetup {
  double amplitude = 0.3;  // m/s^2: about 8 mm at the wall, k eta = 0.06
  double pulse = 0.44;     // s
  double duration = 4.0;   // s of record
  double t_start = 0.6;    // s, analysis window start
};
struct FreeDecayFigures {
  Timed run;
  FreeOscillation sph;
  double f1 = 0.0;                         // Hz, exact linear first mode (THEORY.md 1.2)
  double frequency_error = 0.0;            // relative, signed: f_sph / f1 - 1
  TraceError vs_linear;                    // against run_linear on the same record (25 modes)
  std::vector<double> t, eta, eta_linear;  // s, m
};
FreeDecayFigures run_free_decay(const Config& config, const FreeDecaySetup& setup,
                                const RepeatPolicy& policy);

/// Harmonic forcing a_g = A s(t) sin(2 pi f t) off resonance (f = ratio f1), s a sin^2 ramp over
/// the first two periods; the last `cycles` periods are compared with the linear model at a gauge
/// at a fixed distance from the left wall.
struct HarmonicSetup {
  double ratio = 0.7;       // f / f1
  double amplitude = 0.25;  // m/s^2: about 9 mm at the wall
  double duration = 7.0;    // s
  double cycles = 4.0;      // periods analysed at the end
  double gauge = 0.01;      // m from the left wall
};
struct HarmonicFigures {
  Timed run;
  Harmonic sph, linear;
  double amplitude_ratio = 0.0;   // sph / linear
  double phase_difference = 0.0;  // rad, sph - linear, wrapped to [-pi, pi]
  TraceError vs_linear;           // over the analysed periods
};
HarmonicFigures run_harmonic(const Config& config, const HarmonicSetup& setup,
                             const RepeatPolicy& policy);

// ---- experiments: a free-surface trace at a gauge against digitized data

struct TraceCase {
  std::string name;
  core::TankSpec tank;
  core::Accelerogram record;  // m/s^2, the tank's acceleration
  double gauge = 0.05;        // m from the left wall
  double t0 = 0.0, t1 = 0.0;  // s, compared window
  TwoColumns data;            // s, m
  std::string forcing;        // the forcing convention, in words
};

/// Faltinsen et al. (2000), JFM 407, Fig. 7: L = 1.73 m, H = 1.15 m, h = 0.6 m, sway amplitude
/// 0.032 m, period 1.3 s. The tank starts at rest displaced by +A, X = A cos(2 pi t / T), so
/// a_g = -A w^2 cos(w t) (the PySPH example's convention; its sign matches the data, whose left
/// gauge first falls). Compared over [0, min(duration, 10)] s.
TraceCase faltinsen_case(TwoColumns data, double duration = 10.0);

/// Bouscasse et al. (2013), Series 5: L = 1 m, H = 0.2 m, h = 0.03 m, sway amplitude 0.07 m at
/// 1.231 f1 (T = 2.999 s). X = A sin(w t) with the liquid at rest at t = 0 (the convention of
/// PySPH's st_bouscasse.py): the tank's velocity A w at t = 0 enters as a half-sine pulse of
/// area A w over the first 20 ms, then a_g = -A w^2 sin(w t). data.x is t/T and is converted to
/// s. Runs to 11 T; compared over the data's span (t/T = 8.5 to 11).
TraceCase bouscasse_case(TwoColumns data_t_over_T);

struct TraceFigures {
  Timed run;
  TraceError vs_data;
  std::vector<double> t, eta;  // s, m at the gauge
};
TraceFigures run_trace(const Config& config, const TraceCase& trace, const RepeatPolicy& policy,
                       double output_interval = 0.005);

/// The linear model (25 modes, kReferenceDamping) on the same case, for context.
TraceFigures linear_trace(const TraceCase& trace, double output_interval = 0.005);

// ---- the paper case: El Centro I-ELC180 scaled to 0.2457 g (seed section 3)

/// The eight snapshot times of the seed paper's Figure 6 (s).
inline const std::vector<double> kPaperSnapshotTimes = {24.235, 24.710, 24.970, 25.190,
                                                        25.790, 26.510, 28.825, 29.260};

struct PaperFigures {
  Timed run;
  core::ProbePeak left, right;   // gauges at 0.01 m and 0.39 m from the left wall
  double peak_left_right = 0.0;  // m, max of the two maxima
};
/// Runs the paper's tank on the scaled record over [0, end] with snapshots at the times of
/// kPaperSnapshotTimes that lie inside.
PaperFigures run_paper(const Config& config, const core::Accelerogram& scaled_record, double end,
                       const RepeatPolicy& policy);

/// Reads a PEER AT2 record and scales it to pga_g (in g). Throws std::runtime_error with the
/// path when the file is absent or unreadable.
core::Accelerogram load_scaled_record(const std::string& path, double pga_g);

}  // namespace slosh::bench
