#include "cases.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "slosh/core/potential_model.hpp"
#include "slosh/core/linear_model.hpp"
#include "slosh/core/run.hpp"
#include "slosh/io/record_reader.hpp"

namespace slosh::bench {

namespace {

constexpr double kPi = std::numbers::pi;

// A record sampled every 1 ms from a function of time over [0, duration].
template <class F>
core::Accelerogram record_of(double duration, F accel) {
  const double dt = 0.001;
  const int n = int(std::lround(duration / dt));
  std::vector<double> a(n + 1);
  for (int k = 0; k <= n; ++k) a[k] = accel(k * dt);
  return core::Accelerogram::uniform(dt, std::move(a));
}

double first_frequency(const core::TankSpec& tank) {
  return core::sloshing_omega(tank.length, tank.fill_height, 1) / (2.0 * kPi);
}

}  // namespace

Options beta(double b) {
  return [b](core::NumericsSpec& n) { n.beta = b; };
}
Options wendland(double settle_time) {
  return [settle_time](core::NumericsSpec& n) {
    n.kernel = core::KernelType::kWendlandC2;
    n.settle_time = settle_time;
  };
}
Options delta_sph(double delta) {
  return [delta](core::NumericsSpec& n) { n.density_diffusion = delta; };
}
Options symplectic() {
  return [](core::NumericsSpec& n) { n.integrator = core::Integrator::kSymplectic; };
}
Options auto_dt(double safety) {
  return [safety](core::NumericsSpec& n) {
    n.time_step = core::TimeStepMode::kAuto;
    n.dt_safety = safety;
  };
}
Options all_of(std::vector<Options> options) {
  return [options = std::move(options)](core::NumericsSpec& n) {
    for (const Options& o : options)
      if (o) o(n);
  };
}

double paper_dt(const core::TankSpec& tank, int particles_x) {
  const core::TankSpec paper;  // the seed paper's tank: L = 0.4 m, h_l = 0.1 m
  const double dx_ratio = (tank.length / particles_x) / (paper.length / 60.0);
  const double c0_ratio = std::sqrt(paper.fill_height / tank.fill_height);  // c0 ~ sqrt(h_l)
  return 5e-5 * dx_ratio * c0_ratio;
}

core::SimParams make_params(const Config& config, const core::TankSpec& tank,
                            double peak_ground_acceleration) {
  core::NumericsSpec n;  // the paper's numerics
  n.particles_x = config.particles_x;
  n.dt = config.dt_factor * paper_dt(tank, config.particles_x);
  if (config.options) config.options(n);
  return core::derive_params(tank, core::FluidSpec{}, n, peak_ground_acceleration);
}

std::string describe(const core::SimParams& p) {
  const core::NumericsSpec& n = p.numerics;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "nx=%d ny=%d beta=%g kernel=%s integrator=%s time_step=%s dt_safety=%g dt=%.4g "
                "c0dt/h=%.4f delta=%g alpha=%g settle=%g",
                p.nx, p.ny, n.beta, core::to_string(n.kernel), core::to_string(n.integrator),
                core::to_string(n.time_step), n.dt_safety, p.dt, p.c0 * p.dt / p.h,
                n.density_diffusion, n.artificial_viscosity, n.settle_time);
  std::string out = buf;
  // the reference scheme's options, where set (docs/convergence.md)
  if (n.density_diffusion > 0.0) out += std::string(" form=") + core::to_string(n.diffusion_form);
  if (n.hydrostatic_ghosts) out += " hydrostatic_ghosts=1";
  if (n.local_sound_speed) out += " local_sound_speed=1";
  return out;
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

namespace {

// Runs `run` once, or policy.repeats times when the first run's CPU time is below
// policy.below_seconds, and keeps the first result with the median times.
Timed timed(const RepeatPolicy& policy, const std::function<core::RunResult()>& run) {
  Timed t;
  std::vector<double> walls, cpus;
  for (int r = 0; r < std::max(policy.repeats, 1); ++r) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_seconds();
    core::RunResult result = run();
    cpus.push_back(thread_cpu_seconds() - cpu0);
    walls.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (r == 0) t.result = std::move(result);
    if (cpus.front() >= policy.below_seconds) break;
  }
  t.wall = median(walls);
  t.cpu = median(cpus);
  t.repeats = int(walls.size());
  return t;
}

}  // namespace

Timed run_timed(const core::SimParams& params, const core::Accelerogram& record,
                const core::OutputSpec& output, const RepeatPolicy& policy) {
  Timed t = timed(policy, [&] { return core::run_sph(params, record, output); });
  t.params = params;
  return t;
}

Config potential_config(std::string label, int cells_x) {
  Config c(std::move(label));
  c.potential_cells_x = cells_x;
  return c;
}

Timed run_config(const Config& config, const core::TankSpec& tank, const core::Accelerogram& record,
                 const core::OutputSpec& output, const RepeatPolicy& policy) {
  if (config.potential_cells_x <= 0)
    return run_timed(make_params(config, tank, record.info().pga), record, output, policy);
  core::PotentialSpec spec;
  spec.cells_x = config.potential_cells_x;
  spec.cells_y = std::max(2, config.potential_cells_x / 4);
  spec.damping_ratio = core::laminar_damping_ratio(tank, core::FluidSpec{});
  Timed t = timed(policy, [&] {
    return core::run_potential(tank, core::FluidSpec{}, spec, record, output);
  });
  char buf[160];
  std::snprintf(buf, sizeof buf, "potential cells=%dx%d cfl=%g dt=%.4g zeta=%.4g", spec.cells_x,
                spec.cells_y, spec.cfl, core::potential_time_step(tank, spec), spec.damping_ratio);
  t.description = buf;
  t.points = (spec.cells_x + 1) * (spec.cells_y + 1);
  return t;
}

void parallel_for(int count, int jobs, const std::function<void(int)>& body) {
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int i = next++; i < count; i = next++) body(i);
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::min(jobs, count); ++j) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
}

FreeDecayFigures run_free_decay(const Config& config, const FreeDecaySetup& s,
                                const RepeatPolicy& policy) {
  const core::TankSpec tank;
  const core::Accelerogram rec = record_of(s.duration, [&](double t) {
    return t < s.pulse ? s.amplitude * std::sin(kPi * t / s.pulse) : 0.0;
  });
  core::OutputSpec out;
  out.interval = 0.005;
  out.probes = {{"sixth", tank.length / 6.0}};
  FreeDecayFigures f;
  f.run = run_config(config, tank, rec, out, policy);
  f.f1 = first_frequency(tank);
  const core::RunResult linear =
      core::run_linear(tank, core::FluidSpec{}, {kReferenceDamping, 25}, rec, out);
  f.t = f.run.result.time;
  f.eta = f.run.result.probes[0].elevation;
  f.eta_linear = linear.probes[0].elevation;
  if (!f.run.ok()) return f;
  f.sph = analyse_free_oscillation(f.t, f.eta, s.t_start);
  f.frequency_error = f.sph.frequency / f.f1 - 1.0;
  f.vs_linear = compare_traces(f.t, f.eta, linear.time, f.eta_linear, s.t_start, s.duration);
  return f;
}

HarmonicFigures run_harmonic(const Config& config, const HarmonicSetup& s,
                             const RepeatPolicy& policy) {
  const core::TankSpec tank;
  const double f = s.ratio * first_frequency(tank), period = 1.0 / f;
  const core::Accelerogram rec = record_of(s.duration, [&](double t) {
    const double ramp = t < 2.0 * period ? std::pow(std::sin(0.25 * kPi * t / period), 2) : 1.0;
    return s.amplitude * ramp * std::sin(2 * kPi * f * t);
  });
  core::OutputSpec out;
  out.interval = 0.005;
  out.probes = {{"left", s.gauge}};
  HarmonicFigures h;
  h.run = run_timed(make_params(config, tank, s.amplitude), rec, out, policy);
  if (!h.run.ok()) return h;
  const core::RunResult linear =
      core::run_linear(tank, core::FluidSpec{}, {kReferenceDamping, 25}, rec, out);
  const double t0 = s.duration - s.cycles * period;
  const std::vector<double>& t = h.run.result.time;
  // the forced component fitted together with the free first mode that the ramp leaves, each
  // model's at its own frequency (fit_forced): a fit at f alone reads part of the free
  // oscillation as forced response, the linear reference's (damped at kReferenceDamping) more
  // than SPH's
  const double f1 = first_frequency(tank);
  h.sph = fit_forced(t, h.run.result.probes[0].elevation, f, f1, t0, s.duration);
  h.linear = fit_forced(linear.time, linear.probes[0].elevation, f, f1, t0, s.duration);
  h.amplitude_ratio = h.sph.amplitude / h.linear.amplitude;
  h.phase_difference = std::remainder(h.sph.phase - h.linear.phase, 2.0 * kPi);
  h.vs_linear = compare_traces(t, h.run.result.probes[0].elevation, linear.time,
                               linear.probes[0].elevation, t0, s.duration);
  return h;
}

TraceCase faltinsen_case(TwoColumns data, double duration) {
  TraceCase c;
  c.name = "faltinsen2000";
  c.tank = {1.73, 1.0, 1.15, 0.6};
  const double amp = 0.032, w = 2.0 * kPi / 1.3;
  c.t1 = std::min(duration, 10.0);
  c.record = record_of(c.t1, [&](double t) { return -amp * w * w * std::cos(w * t); });
  c.gauge = 0.05;
  c.data = std::move(data);
  c.forcing = "X = A cos(2 pi t / T), A = 0.032 m, T = 1.3 s, tank at rest at t = 0";
  return c;
}

TraceCase bouscasse_case(TwoColumns data) {
  TraceCase c;
  c.name = "bouscasse2013_s5";
  c.tank = {1.0, 1.0, 0.2, 0.03};
  const double amp = 0.07, w = 1.231 * 2.0 * kPi * first_frequency(c.tank);
  const double period = 2.0 * kPi / w, tau = 0.02;
  for (double& x : data.x) x *= period;
  c.t0 = data.x.front();
  c.t1 = data.x.back();
  c.record = record_of(11.0 * period, [&](double t) {
    const double kick = t < tau ? 0.5 * kPi * amp * w / tau * std::sin(kPi * t / tau) : 0.0;
    return kick - amp * w * w * std::sin(w * t);
  });
  c.gauge = 0.05;
  c.data = std::move(data);
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "X = A sin(w t), A = 0.07 m, w = 1.231 w1 (T = %.4f s), liquid at rest at t = 0",
                period);
  c.forcing = buf;
  return c;
}

TraceFigures run_trace(const Config& config, const TraceCase& trace, const RepeatPolicy& policy,
                       double output_interval) {
  core::OutputSpec out;
  out.interval = output_interval;
  out.probes = {{"gauge", trace.gauge}};
  TraceFigures f;
  f.run = run_config(config, trace.tank, trace.record, out, policy);
  f.t = f.run.result.time;
  f.eta = f.run.result.probes[0].elevation;
  if (f.run.ok())
    f.vs_data = compare_traces(f.t, f.eta, trace.data.x, trace.data.y, trace.t0, trace.t1);
  return f;
}

TraceFigures linear_trace(const TraceCase& trace, double output_interval) {
  core::OutputSpec out;
  out.interval = output_interval;
  out.probes = {{"gauge", trace.gauge}};
  TraceFigures f;
  f.run.result =
      core::run_linear(trace.tank, core::FluidSpec{}, {kReferenceDamping, 25}, trace.record, out);
  f.t = f.run.result.time;
  f.eta = f.run.result.probes[0].elevation;
  f.vs_data = compare_traces(f.t, f.eta, trace.data.x, trace.data.y, trace.t0, trace.t1);
  return f;
}

PaperFigures run_paper(const Config& config, const core::Accelerogram& scaled_record, double end,
                       const RepeatPolicy& policy) {
  const core::TankSpec tank;
  const core::Accelerogram rec = scaled_record.window(0.0, end);
  core::OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}, {"right", 0.39}};
  for (double t : kPaperSnapshotTimes)
    if (t <= end) out.snapshot_times.push_back(t);
  PaperFigures f;
  f.run = run_timed(make_params(config, tank, rec.info().pga), rec, out, policy);
  f.left = f.run.result.probes[0].peak;
  f.right = f.run.result.probes[1].peak;
  f.peak_left_right = std::max(f.left.max, f.right.max);
  return f;
}

core::Accelerogram load_scaled_record(const std::string& path, double pga_g) {
  std::string text;
  try {
    text = io::read_text_file(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) +
                             " (give the path of a PEER AT2 record, e.g. I-ELC180.AT2)");
  }
  const core::Accelerogram record = io::parse_at2(text, path);
  const double pga = record.info().pga;
  if (!(pga > 0.0)) throw std::runtime_error(path + ": the record has no motion");
  return record.scaled(pga_g * core::kGravity / pga);
}

}  // namespace slosh::bench
