#include "slosh/core/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "slosh/core/free_surface.hpp"
#include "slosh/core/integrator.hpp"
#include "slosh/core/linear_model.hpp"
#include "slosh/core/quality.hpp"
#include "slosh/core/sph.hpp"
#include "slosh/core/wall_loads.hpp"

namespace slosh::core {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The fluid state at one instant, read-only: the stepped state itself, or an interpolation
// between the two ends of a step.
struct StateView {
  double t = 0.0;  // s
  const double* x = nullptr;    // m
  const double* y = nullptr;    // m
  const double* u = nullptr;    // m/s
  const double* v = nullptr;    // m/s
  const double* rho = nullptr;  // kg/m^3
  const double* p = nullptr;    // Pa
};

// Reads the state at output instants without touching it, in the order of the particles' ids
// (the engine keeps them in cell order, Particles). With a variable step the steps do not land
// on the output times, so keep() copies the state before a step in which an output falls, and
// at() interpolates linearly between the two ends of the step: second-order accurate in the
// step, like the integrators, and exact at both ends.
class Sampler {
 public:
  explicit Sampler(int n) {
    for (auto* f : {&bx_, &by_, &bu_, &bv_, &brho_, &ix_, &iy_, &iu_, &iv_, &irho_, &ip_})
      f->assign(n, 0.0);
  }
  void keep(const SimState& s) {
    t_before_ = s.time;
    by_id(s.particles, bx_.data(), by_.data(), bu_.data(), bv_.data(), brho_.data(), nullptr);
    kept_ = true;
  }
  // The stepped state itself.
  StateView current(const SimState& s) {
    by_id(s.particles, ix_.data(), iy_.data(), iu_.data(), iv_.data(), irho_.data(), ip_.data());
    return view(s.time);
  }
  // The state at t, with t_before <= t <= s.time for a kept step; the stepped state itself
  // when t is within eps (s) of its time, or nothing was kept.
  StateView at(const SimParams& p, const SimState& s, double t, double eps) {
    if (!kept_ || t >= s.time - eps || s.time <= t_before_) return current(s);
    const double w = std::clamp((t - t_before_) / (s.time - t_before_), 0.0, 1.0), w0 = 1.0 - w;
    const Particles& f = s.particles;
    for (int i = 0; i < p.particles; ++i) {
      const int j = f.id[i];
      ix_[j] = w0 * bx_[j] + w * f.x[i];
      iy_[j] = w0 * by_[j] + w * f.y[i];
      iu_[j] = w0 * bu_[j] + w * f.u[i];
      iv_[j] = w0 * bv_[j] + w * f.v[i];
      irho_[j] = w0 * brho_[j] + w * f.rho[i];
      ip_[j] = tait_pressure(p, irho_[j]);
    }
    return view(t);
  }

 private:
  // The particles' fields into arrays in the order of their ids (the pressure unless p is null).
  static void by_id(const Particles& f, double* x, double* y, double* u, double* v, double* rho,
                    double* p) {
    for (std::size_t i = 0; i < f.id.size(); ++i) {
      const int j = f.id[i];
      x[j] = f.x[i];
      y[j] = f.y[i];
      u[j] = f.u[i];
      v[j] = f.v[i];
      rho[j] = f.rho[i];
      if (p) p[j] = f.p[i];
    }
  }
  StateView view(double t) const {
    return {t, ix_.data(), iy_.data(), iu_.data(), iv_.data(), irho_.data(), ip_.data()};
  }
  bool kept_ = false;
  double t_before_ = 0.0;
  std::vector<double> bx_, by_, bu_, bv_, brho_;    // the state before the step
  std::vector<double> ix_, iy_, iu_, iv_, irho_, ip_;  // the interpolated state
};

// The running time integral I(t) of the wall force, piecewise linear between step ends (the
// force of a step held over it), kept back to the longest window asked of it, so that the
// average over [t - T, t] is (I(t) - I(t - T)) / T at any t, whatever the sampling.
class ForceIntegral {
 public:
  // Starts at t0 with the initial force. What it keeps is at most twice kCompact plus the steps
  // of a window (s) at the largest step dt (s); that much is reserved, so the time-step loop
  // grows it only when steps become smaller than dt.
  void start(double t0, double force0, double window, double dt) {
    const std::size_t steps = 2 * (kCompact + static_cast<std::size_t>(std::ceil(window / dt)) + 2);
    t_.reserve(steps);
    i_.reserve(steps);
    t_.assign(1, t0);
    i_.assign(1, 0.0);
    first_ = 0;
    force0_ = force0;
  }
  void add_step(double t_end, double force) {
    const double dt = t_end - t_.back();
    t_.push_back(t_end);
    i_.push_back(i_.back() + force * dt);
  }
  // Mean force over [t - window, t] (from the start when that is earlier; the initial force
  // at the start itself); t within the kept span. Forgets what lies before t - window.
  double mean(double t, double window) {
    const double t_lo = std::max(t - window, t_[first_]);
    if (t <= t_lo) return force0_;
    const double mean = (integral(t) - integral(t_lo)) / (t - t_lo);
    while (first_ + 1 < t_.size() && t_[first_ + 1] <= t_lo) ++first_;
    if (first_ > kCompact && 2 * first_ > t_.size()) {  // compact in place, no allocation
      t_.erase(t_.begin(), t_.begin() + static_cast<std::ptrdiff_t>(first_));
      i_.erase(i_.begin(), i_.begin() + static_cast<std::ptrdiff_t>(first_));
      first_ = 0;
    }
    return mean;
  }

 private:
  double integral(double t) const {
    const auto lo = t_.begin() + static_cast<std::ptrdiff_t>(first_);
    auto it = std::upper_bound(lo, t_.end(), t);
    if (it == t_.end()) return i_.back();
    if (it == lo) return i_[first_];
    const std::size_t k = static_cast<std::size_t>(it - t_.begin());
    const double w = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
    return i_[k - 1] + w * (i_[k] - i_[k - 1]);
  }
  static constexpr std::size_t kCompact = 4096;  // forgotten entries kept before compacting
  std::vector<double> t_, i_;  // s, N s/m
  std::size_t first_ = 0;
  double force0_ = 0.0;
};

Snapshot take_snapshot(const SimParams& p, const StateView& s, MeasureGrid& grid) {
  Snapshot snap;
  snap.t = s.t;
  const int n = p.particles;
  snap.position.resize(n);
  snap.velocity.resize(n);
  snap.density.assign(s.rho, s.rho + n);
  snap.pressure.assign(s.p, s.p + n);
  for (int i = 0; i < n; ++i) {
    snap.position[i] = {s.x[i], s.y[i]};
    snap.velocity[i] = {s.u[i], s.v[i]};
  }
  build_measure_grid(p, s.x, s.y, s.rho, grid);
  snap.surface = surface_outline(p, grid);
  return snap;
}

}  // namespace

RunResult run_sph(const SimParams& p, const GroundMotion& motion, const OutputSpec& output,
                  const RunControl& control) {
  const Accelerogram& record = motion.horizontal;
  const Clock::time_point start = Clock::now();
  RunResult result;
  result.model = "sph";
  const double t0 = record.start_time(), t1 = record.end_time();
  // Observing never changes the run: the steps depend on the state and the record alone (the
  // integrator's step_size()), and samples and snapshots read the state, or interpolate it
  // within the step in which they fall, without rebuilding or re-timing anything. With a fixed
  // step the output interval is rounded to a whole number of steps, so that samples fall on
  // step ends and read the state itself.
  const TimeIntegrator& integrator = integrator_for(p.numerics.integrator);
  const double out_interval =
      integrator.variable_step(p)
          ? output.interval
          : double(std::max<std::int64_t>(1, std::llround(output.interval / p.dt))) * p.dt;
  const std::size_t n_out = static_cast<std::size_t>((t1 - t0) / out_interval + 1e-9) + 1;
  const double eps = 1e-9 * out_interval;  // s, times closer than this are the same
  // a step below this ends the run: the flow has become too violent for the criteria
  const double dt_floor = 1e-3 * p.dt;

  // snapshot times: the requested times within the record
  std::vector<double> snap_times;
  for (double ts : output.snapshot_times) snap_times.push_back(std::clamp(ts, t0, t1));
  std::sort(snap_times.begin(), snap_times.end());
  std::size_t next_snap = 0;

  result.time.reserve(n_out);
  result.force.reserve(n_out);
  for (auto* series : {&result.diagnostics.kinetic_energy, &result.diagnostics.potential_energy,
                       &result.diagnostics.elastic_energy, &result.diagnostics.ground_work,
                       &result.diagnostics.ground_speed_bound})
    series->reserve(n_out);
  for (const Probe& probe : output.probes) {
    ProbeSeries series;
    series.probe = probe;
    series.elevation.reserve(n_out);
    result.probes.push_back(std::move(series));
  }
  for (const PressureProbe& probe : output.pressure_probes) {
    PressureSeries series;
    series.probe = probe;
    series.pressure.reserve(n_out);
    result.pressure_probes.push_back(std::move(series));
  }
  LoadSeries& loads = result.loads;
  for (auto* series : {&loads.moment_ebp, &loads.moment_ibp, &loads.roof_force})
    series->reserve(n_out);
  loads.filter =
      "wall pressure: Shepard average (Wendland C2 kernel of support h) of the fluid particles' "
      "Tait pressures carried hydrostatically to the wall point, p_j + rho_j f.(r_w - r_j) with "
      "f the tank-frame body force; a point whose kernel sum is below 1/4 is dry (0); each "
      "series is the time average over [t - force_window, t] of the values measured at the end "
      "of every k-th step (k = force_window / (20 dt), at least 1) and held until the next; "
      "moments and roof force integrate the wall profiles (cells of min(dx, dy))";

  SimState s = make_initial_state(p, control.perturbation_seed);
  set_threads(s, control.threads);
  result.diagnostics.threads = s.worker.get() ? 2 : 1;
  Diagnostics& diag = result.diagnostics;
  diag.mass_initial = p.mass * p.particles;
  // optional settling at rest before the record starts (NumericsSpec::settle_time)
  if (const StepStatus settled = settle(p, s, control.cancel); !settled.ok) {
    result.status = control.cancel && control.cancel->load() ? RunStatus::kCancelled
                                                             : RunStatus::kDiverged;
    result.reason = settled.reason;
    result.end_time = t0;
    diag.wall_seconds = seconds_since(start);
    return result;
  }
  s.time = t0;

  MeasureGrid grid;
  Sampler sampler(p.particles);
  ForceIntegral force;
  // the wall loads, averaged over the force window like the base shear: measured at the end of
  // every stride-th step (at least 20 measurements per window at the largest step) and held
  // until the next, which depends on the step count alone, not on the output; channel
  // g < gauges is gauge g, then the EBP and IBP moments and the roof force
  WallPressureMeter meter(p, output.pressure_probes);
  const std::size_t gauges = output.pressure_probes.size(), channels = gauges + 3;
  std::vector<ForceIntegral> load_integral(channels);
  std::vector<double> load_value(channels, 0.0);
  const std::int64_t stride =
      std::max<std::int64_t>(1, std::int64_t(std::floor(output.force_window / (20.0 * p.dt))));
  auto measure_loads = [&](GroundAccel a_g) {
    const Particles& f = s.particles;
    meter.measure(f.x.data(), f.y.data(), f.rho.data(), f.p.data(), -a_g.x, -(kGravity + a_g.y));
    for (std::size_t g = 0; g < gauges; ++g) load_value[g] = meter.probe_pressure()[g];
    load_value[gauges] = meter.loads().moment_ebp;
    load_value[gauges + 1] = meter.loads().moment_ibp;
    load_value[gauges + 2] = meter.loads().roof_force;
  };
  // peaks over every step of the windowed loads: max for the gauges and the roof, max |.| for
  // the moments
  std::vector<double> load_peak(channels, 0.0), load_peak_t(channels, t0);
  auto track_load_peaks = [&](double t) {
    for (std::size_t c = 0; c < channels; ++c) {
      const double m = load_integral[c].mean(t, output.force_window);
      const bool absolute = c == gauges || c == gauges + 1;
      const double v = absolute ? std::abs(m) : m;
      if (v > load_peak[c]) {
        load_peak[c] = v;
        load_peak_t[c] = t;
      }
    }
  };
  // pairs within h, summed over every kPairsEvery-th sample (a count over the whole list, a
  // few per cent of a short-step run's time if taken at every sample)
  constexpr std::size_t kPairsEvery = 16;
  double pairs_sum = 0.0;
  std::size_t pairs_counts = 0;
  // The energy balance (Diagnostics::ground_work): the work of the ground and the integral of
  // |a_g| at the start and the end of the last step, by the trapezoidal rule over each step
  // (second order, as the integrators), interpolated linearly to samples within a step.
  double work_before = 0.0, work = 0.0, bound_before = 0.0, bound = 0.0, t_step_before = t0;
  double potential0 = 0.0, elastic0 = 0.0;  // J/m, at the first sample
  // the liquid's momentum, kg m/s per m, at the end of a step (the step's own sums,
  // StateDiagnostics::momentum), first of the state at t0 once its lists are built
  Momentum momentum_end;
  auto sample = [&](const StateView& view) {
    const double w = s.time > t_step_before
                         ? std::clamp((view.t - t_step_before) / (s.time - t_step_before), 0.0, 1.0)
                         : 1.0;
    if (result.time.empty()) {
      potential0 = potential_energy(p, view.y);
      elastic0 = elastic_energy(p, view.rho);
    }
    diag.potential_energy.push_back(potential_energy(p, view.y) - potential0);
    diag.elastic_energy.push_back(elastic_energy(p, view.rho) - elastic0);
    diag.ground_work.push_back(work_before + w * (work - work_before));
    diag.ground_speed_bound.push_back(bound_before + w * (bound - bound_before));
    if (result.time.size() % kPairsEvery == 0) {
      pairs_sum += double(pairs_within_support(p, s));
      ++pairs_counts;
    }
    result.time.push_back(view.t);
    build_measure_grid(p, view.x, view.y, view.rho, grid);
    for (ProbeSeries& series : result.probes)
      series.elevation.push_back(probe_elevation(p, grid, series.probe.x));
    result.force.push_back(force.mean(view.t, output.force_window));
    for (std::size_t g = 0; g < gauges; ++g)
      result.pressure_probes[g].pressure.push_back(load_integral[g].mean(view.t, output.force_window));
    loads.moment_ebp.push_back(load_integral[gauges].mean(view.t, output.force_window));
    loads.moment_ibp.push_back(load_integral[gauges + 1].mean(view.t, output.force_window));
    loads.roof_force.push_back(load_integral[gauges + 2].mean(view.t, output.force_window));
    diag.kinetic_energy.push_back(kinetic_energy(p, view.u, view.v));
  };
  auto snapshot = [&](const StateView& view) {
    result.snapshots.push_back(take_snapshot(p, view, grid));
    ++next_snap;
  };

  // the state at t0, with the wall force of the initial rates
  refresh_neighbours(p, s);
  momentum_end = liquid_momentum(p, s);
  ParticleRates initial_rates;
  compute_rates(p, s, motion.at(s.time), initial_rates);
  force.start(t0, s.diagnostics.wall_force, output.force_window, p.dt);
  ForceIntegral bounce_force;  // the reflections' x-force, windowed as the base shear
  bounce_force.start(t0, 0.0, output.force_window, p.dt);
  double bounce_peak = 0.0;  // N/m
  double force_peak = std::abs(s.diagnostics.wall_force), force_peak_t = t0;  // N/m, s
  measure_loads(motion.at(s.time));
  for (std::size_t c = 0; c < channels; ++c) {
    load_integral[c].start(t0, load_value[c], output.force_window, p.dt);
    load_peak[c] = c == gauges || c == gauges + 1 ? std::abs(load_value[c]) : load_value[c];
  }
  sample(sampler.current(s));
  while (next_snap < snap_times.size() && snap_times[next_snap] <= t0 + eps) snapshot(sampler.current(s));

  // the first report comes at the first check (step 256), so that an estimate exists at once
  Clock::time_point last_report =
      start - std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(control.progress_interval));
  std::int64_t next_sample = 1;  // index of the next output sample
  auto sample_time = [&] { return t0 + double(next_sample) * out_interval; };
  for (std::int64_t k = 1; s.time < t1 - eps; ++k) {
    const double dt = integrator.step_size(p, s, t1 - s.time);
    if (dt < dt_floor) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "time step %.3g s below %.3g s (speed %.3g m/s, acceleration %.3g m/s^2) "
                    "at t = %.5f s",
                    dt, dt_floor, s.diagnostics.max_speed, s.diagnostics.max_acceleration,
                    s.time);
      result.status = RunStatus::kDiverged;
      result.reason = why;
      break;
    }
    // keep the state before a step in which a sample or a snapshot falls
    const bool observed =
        (next_sample < static_cast<std::int64_t>(n_out) && sample_time() < s.time + dt - eps) ||
        (next_snap < snap_times.size() && snap_times[next_snap] < s.time + dt - eps);
    if (observed) sampler.keep(s);
    const GroundAccel a_begin = motion.at(s.time), a_end = motion.at(s.time + dt);
    const Momentum momentum_begin = momentum_end;
    t_step_before = s.time;
    const StepStatus status = integrator.advance(p, s, dt, a_begin, a_end);
    momentum_end = s.diagnostics.momentum;
    work_before = work;
    bound_before = bound;
    work -= 0.5 * dt * (a_begin.x * momentum_begin.x + a_begin.y * momentum_begin.y +
                        a_end.x * momentum_end.x + a_end.y * momentum_end.y);
    bound += 0.5 * dt * (std::hypot(a_begin.x, a_begin.y) + std::hypot(a_end.x, a_end.y));
    force.add_step(s.time, s.diagnostics.wall_force);
    bounce_force.add_step(s.time, s.diagnostics.bounce_force);
    if (k % stride == 0) measure_loads(a_end);
    for (std::size_t c = 0; c < channels; ++c) load_integral[c].add_step(s.time, load_value[c]);
    diag.max_speed = std::max(diag.max_speed, s.diagnostics.max_speed);
    if (!status.ok) {
      result.status = RunStatus::kDiverged;
      result.reason = status.reason;
      break;
    }
    // samples first: the force integral forgets what lies before the latest window asked of it
    while (next_sample < static_cast<std::int64_t>(n_out) && sample_time() <= s.time + eps) {
      sample(sampler.at(p, s, sample_time(), eps));
      ++next_sample;
    }
    while (next_snap < snap_times.size() && snap_times[next_snap] <= s.time + eps)
      snapshot(sampler.at(p, s, snap_times[next_snap], eps));
    // the peak base shear over every step of the windowed force, not only at the samples
    if (const double f = force.mean(s.time, output.force_window); std::abs(f) > force_peak) {
      force_peak = std::abs(f);
      force_peak_t = s.time;
    }
    bounce_peak = std::max(bounce_peak, std::abs(bounce_force.mean(s.time, output.force_window)));
    track_load_peaks(s.time);
    if ((k & 255) == 0) {
      if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
        result.status = RunStatus::kCancelled;
        result.reason = "cancelled";
        break;
      }
      if (control.on_progress && seconds_since(last_report) >= control.progress_interval) {
        last_report = Clock::now();
        const double elapsed = seconds_since(start);
        Progress progress;
        progress.steps = k;
        progress.fraction = t1 > t0 ? (s.time - t0) / (t1 - t0) : 1.0;
        progress.sim_time = s.time;
        progress.steps_per_second = elapsed > 0.0 ? double(k) / elapsed : 0.0;
        progress.eta_seconds =
            progress.fraction > 0.0 ? elapsed * (1.0 - progress.fraction) / progress.fraction : 0.0;
        control.on_progress(progress);
      }
    }
  }

  result.end_time = s.time;
  diag.steps = s.step;
  diag.max_density_deviation = s.diagnostics.max_density_deviation;
  diag.bounce_events = s.diagnostics.bounce_events;
  const std::vector<std::uint8_t>& bounced = s.diagnostics.bounced;
  diag.bounced_particles = std::count_if(bounced.begin(), bounced.end(), [](std::uint8_t b) { return b > 0; });
  // more than once per first-mode period (omega_1^2 = g k_1 tanh(k_1 h), THEORY.md 1.2)
  const double period1 =
      2.0 * std::numbers::pi / sloshing_omega(p.tank.length, p.tank.fill_height, 1);
  const double repeated = std::max(1.0, (s.time - t0) / period1);
  diag.bounced_repeatedly = std::count_if(bounced.begin(), bounced.end(),
                                          [repeated](std::uint8_t b) { return double(b) > repeated; });
  const Particles& fluid = s.particles;
  int inside = 0;
  for (int i = 0; i < p.particles; ++i)
    inside += (fluid.x[i] >= 0.0 && fluid.x[i] <= p.tank.length && fluid.y[i] >= 0.0 &&
               fluid.y[i] <= p.tank.height);
  diag.mass_final = p.mass * inside;
  diag.bounce_force_max_abs = bounce_peak;
  diag.pairs_per_step = pairs_counts == 0 ? 0.0 : pairs_sum / double(pairs_counts);
  compute_peaks(result);
  result.force_max_abs = force_peak;
  result.force_t_max = force_peak_t;
  for (std::size_t g = 0; g < gauges; ++g) {
    result.pressure_probes[g].max = load_peak[g];
    result.pressure_probes[g].t_max = load_peak_t[g];
  }
  loads.moment_ebp_max_abs = load_peak[gauges];
  loads.moment_ebp_t_max = load_peak_t[gauges];
  loads.moment_ibp_max_abs = load_peak[gauges + 1];
  loads.moment_ibp_t_max = load_peak_t[gauges + 1];
  loads.roof_force_max = load_peak[gauges + 2];
  loads.roof_force_t_max = load_peak_t[gauges + 2];
  if (result.status == RunStatus::kSucceeded) assess_quality(p, result);
  diag.wall_seconds = seconds_since(start);
  return result;
}

}  // namespace slosh::core
