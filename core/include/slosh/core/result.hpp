#pragma once
// The outcome of a run, the same for every model (SPH or linear modal): time series at the
// output interval, peaks, particle snapshots and diagnostics.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace slosh::core {

/// A point or vector in the tank's plane (m, or m/s for velocities).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// A free-surface gauge: a vertical line at distance x from the left wall.
struct Probe {
  std::string name;
  double x = 0.0;  // m from the left wall
};

/// A wall of the rectangular tank: the two side walls (x = 0 and x = L), the bottom (y = 0) and
/// the roof (y = H).
enum class Wall { kLeft, kRight, kBottom, kRoof };
const char* to_string(Wall wall);

/// A pressure gauge on a wall: at is the height above the bottom on a side wall, the distance
/// from the left wall on the bottom and the roof.
struct PressureProbe {
  std::string name;
  Wall wall = Wall::kLeft;
  double at = 0.0;  // m
};

/// What a run records. Times are in the record's time base (s).
struct OutputSpec {
  double interval = 0.01;               // s between samples of the time series
  // s, the base shear of an SPH run at a sample time t is the time average of the wall force
  // over [t - force_window, t] (instantaneous WCSPH forces carry acoustic noise: the sound
  // crosses the paper's 0.1 m of water in 7 ms). Independent of the interval, so that the
  // series do not depend on how often they are sampled.
  double force_window = 0.01;
  std::vector<Probe> probes;            // free-surface gauges
  std::vector<PressureProbe> pressure_probes;  // wall pressure gauges (docs/loads.md)
  std::vector<double> snapshot_times;   // s, particle snapshots (SPH only), ascending
};

// kOutOfRange: the model stopped where its premises stop (the potential-flow model's
// PotentialLimits, potential_model.hpp), not a numerical failure; the series hold what was
// computed until then.
enum class RunStatus { kSucceeded, kDiverged, kCancelled, kOutOfRange };
const char* to_string(RunStatus status);

/// The largest and smallest elevation at a probe, with their times.
struct ProbePeak {
  double max = 0.0;    // m above the still level
  double t_max = 0.0;  // s
  double min = 0.0;    // m (negative: below the still level)
  double t_min = 0.0;  // s
};

/// Elevation history at one probe.
struct ProbeSeries {
  Probe probe;
  std::vector<double> elevation;  // m above the still level, one per entry of RunResult::time
  ProbePeak peak;
};

/// Pressure history at one wall gauge, and its largest value.
struct PressureSeries {
  PressureProbe probe;
  std::vector<double> pressure;  // Pa, gauge (hydrostatic included), one per RunResult::time
  double max = 0.0;              // Pa, largest pressure
  double t_max = 0.0;            // s
};

/// The design loads of the liquid on the tank per metre of breadth (docs/loads.md): the
/// overturning moments about the centre line of the bottom, counter-clockwise positive (x to
/// the right, y up), so that a tank accelerating toward +x sees a positive moment, and the
/// force on the roof. The weight of the liquid at rest has no moment about the centre line
/// (the at-rest pressures are symmetric), so at rest both moments are zero.
struct LoadSeries {
  std::vector<double> moment_ebp;  // N m/m, side-wall pressures only (ACI 350.3 "EBP")
  std::vector<double> moment_ibp;  // N m/m, side walls and bottom (ACI 350.3 "IBP")
  std::vector<double> roof_force;  // N/m, upward positive, zero while the liquid is below it
  double moment_ebp_max_abs = 0.0, moment_ebp_t_max = 0.0;  // N m/m, s
  double moment_ibp_max_abs = 0.0, moment_ibp_t_max = 0.0;  // N m/m, s
  double roof_force_max = 0.0, roof_force_t_max = 0.0;      // N/m, s
  std::string filter;  // how the model obtains the pressures (what is averaged, what ignored)
};

/// The state of every particle at one instant, and the free-surface outline (seed eq. 19).
struct Snapshot {
  double t = 0.0;                 // s
  std::vector<Vec2> position;     // m
  std::vector<Vec2> velocity;     // m/s, relative to the tank
  std::vector<double> density;    // kg/m^3
  std::vector<double> pressure;   // Pa, gauge (Tait, seed eq. 13)
  std::vector<Vec2> surface;      // m, free-surface polyline from the left to the right wall
};

/// Run-wide figures used to judge a run's quality and cost.
struct Diagnostics {
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
  double max_density_deviation = 0.0;   // max over particles and steps of |rho/rho0 - 1|
  double max_speed = 0.0;               // m/s, max over particles and time steps
  std::int64_t bounce_events = 0;       // bounce-back reflections (seed eq. 15)
  std::int64_t bounced_particles = 0;   // distinct particles reflected at least once
  double bounce_force_max_abs = 0.0;    // N/m, largest |x-force of the reflections on the
                                        // liquid|, windowed as the base shear, which it is not
                                        // part of (the base shear is the ghosts' force)
  std::int64_t bounced_repeatedly = 0;  // particles reflected more than once per first-mode
                                        // sloshing period of the record, on average
  int threads = 1;                      // threads the steps ran on (SPH)
  double pairs_per_step = 0.0;          // mean (fluid particle, neighbour) pairs closer than h,
                                        // each fluid pair counted from both sides: the kernel
                                        // evaluations of a rate evaluation (at every 16th
                                        // output sample, the first included)
  double mass_initial = 0.0;            // kg per m of breadth
  double mass_final = 0.0;              // kg per m of breadth
  std::vector<double> kinetic_energy;   // J per m of breadth, one per entry of RunResult::time
  // The energy balance in the tank's frame (SPH; empty for the linear model), J per m of
  // breadth at RunResult::time: the potential energy sum m g y and the elastic energy
  // sum m e(rho) of the Tait law (sph.hpp elastic_energy), each less its value at the first
  // sample, and the work done on the liquid by the ground, the integral of the inertial body
  // force -a_g(t) on the liquid's momentum, -integral a_g(t) sum m u dt. What the liquid
  // holds beyond what it was given, kinetic + potential + elastic - ground_work, is the energy
  // the scheme created; the opposite is what it dissipated (docs/quality.md).
  std::vector<double> potential_energy;
  std::vector<double> elastic_energy;
  std::vector<double> ground_work;
  // m/s at RunResult::time: the integral of |a_g| from the start, the largest rms speed the
  // ground can have given a liquid that started at rest in equilibrium (docs/quality.md);
  // used by the verdict, not written out.
  std::vector<double> ground_speed_bound;
};

/// Statistics of one peak over the members of an ensemble that succeeded. sd is the sample
/// standard deviation (n - 1 in the denominator, 0 for one member); p84 the 84th percentile,
/// interpolated linearly between the order statistics (Hyndman & Fan 1996, definition 7): for a
/// normal spread, mean + 1 sd.
struct EnsembleStats {
  double mean = 0.0;
  double sd = 0.0;
  double min = 0.0;
  double max = 0.0;
  double p84 = 0.0;
};

/// The statistics of a set of values (see EnsembleStats); all zero for an empty set.
EnsembleStats ensemble_stats(std::vector<double> values);

/// One ensemble member: its outcome, peaks and series.
struct EnsembleMember {
  int member = 0;                   // 0 is the unperturbed lattice
  RunStatus status = RunStatus::kSucceeded;
  std::string reason;               // empty on success
  double end_time = 0.0;            // s, last simulated time
  std::vector<ProbePeak> probes;    // in the order of RunResult::probes
  double force_max_abs = 0.0;       // N/m, as RunResult::force_max_abs
  double force_t_max = 0.0;         // s
  double moment_ebp_max_abs = 0.0;  // N m/m, as LoadSeries::moment_ebp_max_abs
  double moment_ibp_max_abs = 0.0;  // N m/m
  std::vector<std::vector<double>> elevation;  // m, per probe, at RunResult::time (shorter
                                               // when the member stopped early)
  std::vector<double> force;        // N/m, at RunResult::time
};

/// An ensemble: members that differ only by a perturbation of the initial positions
/// (run_ensemble(), ensemble.hpp), and the statistics of their peaks over the members that
/// succeeded.
struct EnsembleResult {
  int members = 0;
  std::uint64_t seed = 0;
  int succeeded = 0;                      // members in the statistics
  std::vector<EnsembleStats> probe_max;   // per probe: of the members' peak maxima
  std::vector<EnsembleStats> probe_min;   // per probe: of the members' peak minima
  EnsembleStats force_max_abs;            // of the members' max |base shear|
  EnsembleStats moment_ebp_max_abs;       // of the members' max |EBP moment|
  EnsembleStats moment_ibp_max_abs;       // of the members' max |IBP moment|
  std::vector<EnsembleMember> member;     // every member, member 0 first
  // the envelope of the members that succeeded at each entry of RunResult::time: per probe the
  // lowest and highest elevation (m), and the lowest and highest force (N/m)
  std::vector<std::vector<double>> elevation_low, elevation_high;
  std::vector<double> force_low, force_high;
};

/// One check of a result against a premise of the method (quality.hpp).
struct QualityCheck {
  std::string name;   // e.g. "density_deviation"
  double value = 0.0;
  double limit = 0.0;
  bool ok = true;     // value within the limit
  std::string why;    // what the limit is and where it comes from
};

/// The verdict on a result: "ok" when every check passes, "suspect" otherwise. A suspect
/// result still succeeded; the checks say why it should not be trusted as it is.
struct Quality {
  std::string verdict = "ok";
  std::vector<QualityCheck> checks;
};

/// Everything a run produced. When status is not kSucceeded the series hold what was computed
/// up to end_time, and reason says what went wrong and when.
struct RunResult {
  std::string model;            // "sph", "linear" or "potential"
  std::string model_choice;     // why this model ran when the job asked for "auto"; else empty
  RunStatus status = RunStatus::kSucceeded;
  std::string reason;           // empty on success
  double end_time = 0.0;        // s, last simulated time
  std::vector<double> time;     // s, output times
  std::vector<ProbeSeries> probes;
  std::vector<double> force;    // N per m of breadth: horizontal force of the walls on the
                                // liquid (the base shear), positive toward +x; for SPH the
                                // average over OutputSpec::force_window before each sample
  double force_max_abs = 0.0;   // N per m; for SPH the largest |windowed force| over every
                                // time step, so it does not depend on the output interval
  double force_t_max = 0.0;     // s
  std::vector<PressureSeries> pressure_probes;  // in the order of OutputSpec::pressure_probes
  LoadSeries loads;             // moments and roof force, at RunResult::time
  std::vector<Snapshot> snapshots;
  Diagnostics diagnostics;
  // an ensemble's members and statistics; the series and peaks above are member 0's
  std::optional<EnsembleResult> ensemble;
  std::optional<Quality> quality;  // SPH results (assess_quality(), quality.hpp)
};

/// Fills the peak fields of a result from its series (probe max/min, max |force|, gauge
/// pressure max, max |moment|, roof force max).
void compute_peaks(RunResult& result);

}  // namespace slosh::core
