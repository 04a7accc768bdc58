#include "slosh/core/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "slosh/core/free_surface.hpp"
#include "slosh/core/sph.hpp"

namespace slosh::core {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Snapshot take_snapshot(const SimParams& p, const SimState& s) {
  Snapshot snap;
  snap.t = s.time;
  const int n = p.particles;
  snap.position.resize(n);
  snap.velocity.resize(n);
  snap.density.assign(s.rho.begin(), s.rho.end());
  snap.pressure.assign(s.p.begin(), s.p.end());
  for (int i = 0; i < n; ++i) {
    snap.position[i] = {s.x[i], s.y[i]};
    snap.velocity[i] = {s.u[i], s.v[i]};
  }
  snap.surface = surface_outline(p, s);
  return snap;
}

}  // namespace

RunResult run_sph(const SimParams& p, const Accelerogram& record, const OutputSpec& output,
                  const RunControl& control) {
  const Clock::time_point start = Clock::now();
  RunResult result;
  result.model = "sph";
  const double t0 = record.start_time(), t1 = record.end_time();
  // With a fixed step the run takes n_steps of p.dt, samples every out_every steps and takes each
  // snapshot at the step nearest its time. With the variable step of the symplectic integrator
  // (TimeStepMode::kAuto), each step is the smallest of the stability limit, p.dt and what is
  // left to the next sample or snapshot time, split evenly so that the steps land on it.
  const bool variable = p.numerics.integrator == Integrator::kSymplectic &&
                        p.numerics.time_step == TimeStepMode::kAuto;
  const std::int64_t n_steps =
      std::max<std::int64_t>(0, std::llround(std::ceil((t1 - t0) / p.dt - 1e-9)));
  const std::int64_t out_every = std::max<std::int64_t>(1, std::llround(output.interval / p.dt));
  const double out_interval = variable ? output.interval : double(out_every) * p.dt;
  const std::size_t n_out = static_cast<std::size_t>((t1 - t0) / out_interval + 1e-9) + 1;
  // a step below this ends the run: the flow has become too violent for the criteria
  const double dt_floor = 1e-3 * p.dt;

  // snapshot steps (fixed step): the steps nearest the requested times; snapshot times
  // (variable step): the requested times within the record
  std::vector<std::int64_t> snap_steps;
  std::vector<double> snap_times;
  for (double ts : output.snapshot_times) {
    snap_steps.push_back(std::clamp<std::int64_t>(std::llround((ts - t0) / p.dt), 0, n_steps));
    snap_times.push_back(std::clamp(ts, t0, t1));
  }
  std::sort(snap_steps.begin(), snap_steps.end());
  std::sort(snap_times.begin(), snap_times.end());
  std::size_t next_snap = 0;

  result.time.reserve(n_out);
  result.force.reserve(n_out);
  result.diagnostics.kinetic_energy.reserve(n_out);
  for (const Probe& probe : output.probes) {
    ProbeSeries series;
    series.probe = probe;
    series.elevation.reserve(n_out);
    result.probes.push_back(std::move(series));
  }

  SimState s = make_initial_state(p);
  set_threads(s, control.threads);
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

  std::int64_t refreshed_at = -1;  // step at which the output sample last rebuilt the lists
  auto sample = [&](double force) {
    refresh_neighbours(p, s);
    refreshed_at = s.step;
    result.time.push_back(s.time);
    for (ProbeSeries& series : result.probes)
      series.elevation.push_back(probe_elevation(p, s, series.probe.x));
    result.force.push_back(force);
    diag.kinetic_energy.push_back(kinetic_energy(p, s));
    for (int i = 0; i < p.particles; ++i)
      diag.max_speed = std::max(diag.max_speed, std::hypot(s.u[i], s.v[i]));
  };
  auto snapshots_due = [&](std::int64_t k) {
    auto due = [&] {
      if (next_snap >= snap_steps.size()) return false;
      return variable ? snap_times[next_snap] <= s.time + 1e-9 * out_interval
                      : snap_steps[next_snap] == k;
    };
    while (due()) {
      // the lists are already current when an output sample rebuilt them at this step
      if (refreshed_at != s.step) refresh_neighbours(p, s);
      result.snapshots.push_back(take_snapshot(p, s));
      ++next_snap;
    }
  };

  // the state at t0, with the wall force of the initial rates
  refresh_neighbours(p, s);
  compute_rates(p, s, record.at(s.time));
  sample(s.wall_force);
  snapshots_due(0);

  double force_sum = 0.0;
  std::int64_t force_count = 0;
  // the first report comes at the first check (step 256), so that an estimate exists at once
  Clock::time_point last_report =
      start - std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(control.progress_interval));
  std::int64_t next_sample = 1;  // index of the next output sample
  // the next step of the variable-step run: the stability limit, at most p.dt, split evenly
  // over what is left to the next sample, snapshot or the end of the record
  auto next_dt = [&] {
    double target = std::min(t1, t0 + double(next_sample) * out_interval);
    if (next_snap < snap_times.size()) target = std::min(target, snap_times[next_snap]);
    const double left = target - s.time;
    const double limit =
        std::min(p.dt, p.numerics.dt_safety *
                           time_step_limits(p.numerics.integrator, p.h, p.c0, p.nu, s.max_speed,
                                                            s.max_acceleration).dt());
    if (limit < dt_floor) return limit;
    return left / std::ceil(left / limit - 1e-9);
  };
  for (std::int64_t k = 1;; ++k) {
    StepStatus status;
    if (variable) {
      if (s.time >= t1 - 1e-9 * out_interval) break;
      const double dt = next_dt();
      if (dt < dt_floor) {
        char why[160];
        std::snprintf(why, sizeof why,
                      "time step %.3g s below %.3g s (speed %.3g m/s, acceleration %.3g m/s^2) "
                      "at t = %.5f s",
                      dt, dt_floor, s.max_speed, s.max_acceleration, s.time);
        result.status = RunStatus::kDiverged;
        result.reason = why;
        break;
      }
      status = step_symplectic(p, s, dt, record.at(s.time), record.at(s.time + dt));
    } else {
      if (k > n_steps) break;
      status = step(p, s, record.at(s.time));
    }
    force_sum += s.wall_force;
    ++force_count;
    if (!status.ok) {
      result.status = RunStatus::kDiverged;
      result.reason = status.reason;
      break;
    }
    const bool sample_due =
        variable ? s.time >= t0 + double(next_sample) * out_interval - 1e-9 * out_interval
                 : k % out_every == 0;
    if (sample_due) {
      sample(force_sum / double(force_count));
      force_sum = 0.0;
      force_count = 0;
      ++next_sample;
    }
    snapshots_due(k);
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
  diag.max_density_deviation = s.max_density_deviation;
  diag.bounce_events = s.bounce_events;
  diag.bounced_particles = std::count(s.bounced.begin(), s.bounced.end(), std::uint8_t{1});
  int inside = 0;
  for (int i = 0; i < p.particles; ++i)
    inside += (s.x[i] >= 0.0 && s.x[i] <= p.tank.length && s.y[i] >= 0.0 &&
               s.y[i] <= p.tank.height);
  diag.mass_final = p.mass * inside;
  compute_peaks(result);
  diag.wall_seconds = seconds_since(start);
  return result;
}

}  // namespace slosh::core
