// Linear modal sloshing (THEORY.md section 1) with the exact piecewise-linear stepper of
// Nigam & Jennings (1969), written as in linear_ref.py: the exact particular solution of a
// ramp plus the exact homogeneous propagation.

#include "slosh/core/linear_model.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

namespace slosh::core {
namespace {

// Homogeneous state transition over a step dt of x'' + 2 zeta w x' + w^2 x = 0:
// [x1, v1] = [[a11, a12], [a21, a22]] [x0, v0]. Valid for any zeta >= 0 (under-, critically
// and over-damped), with s(t) = sin(w_d t)/w_d, t or sinh(w_h t)/w_h respectively.
struct Transition {
  double a11 = 1.0, a12 = 0.0, a21 = 0.0, a22 = 1.0;
};

Transition transition(double omega, double zeta, double dt) {
  assert(zeta >= 0.0 && dt >= 0.0);
  const double sigma = zeta * omega;  // 1/s, decay rate
  const double disc = 1.0 - zeta * zeta;
  double c = 1.0, s = dt;
  if (disc > 0.0) {
    const double wd = omega * std::sqrt(disc);
    c = std::cos(wd * dt);
    s = std::sin(wd * dt) / wd;
  } else if (disc < 0.0) {
    const double wh = omega * std::sqrt(-disc);
    c = std::cosh(wh * dt);
    s = std::sinh(wh * dt) / wh;
  }
  const double e = std::exp(-sigma * dt);
  Transition tr;
  tr.a11 = e * (c + sigma * s);
  tr.a12 = e * s;
  tr.a21 = -e * omega * omega * s;
  tr.a22 = e * (c - sigma * s);
  return tr;
}

// Advances (x, v) over one step of length dt for the forcing f linear from f0 to f1: the
// particular solution of f0 + slope tau is x_p = f/w^2 - 2 zeta slope/w^3, v_p = slope/w^2.
void exact_step(const Transition& tr, double omega, double zeta, double dt, double f0,
                double f1, double& x, double& v) {
  const double w2 = omega * omega;
  const double slope = (f1 - f0) / dt;
  const double shift = 2.0 * zeta * slope / (w2 * omega);
  const double vp = slope / w2;
  const double y0 = x - (f0 / w2 - shift);
  const double yv0 = v - vp;
  x = tr.a11 * y0 + tr.a12 * yv0 + (f1 / w2 - shift);
  v = tr.a21 * y0 + tr.a22 * yv0 + vp;
}

// Per-mode transitions for the step lengths met so far; most records need one or a few.
class TransitionCache {
 public:
  TransitionCache(const std::vector<SloshMode>& modes, double zeta) : modes_(modes), zeta_(zeta) {}

  const std::vector<Transition>& get(double dt) {
    const double tol = 1e-15 + 1e-13 * dt;
    if (last_ < entries_.size() && std::abs(entries_[last_].dt - dt) <= tol) {
      return entries_[last_].tr;
    }
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      if (std::abs(entries_[i].dt - dt) <= tol) {
        last_ = i;
        return entries_[i].tr;
      }
    }
    Entry entry{dt, {}};
    entry.tr.reserve(modes_.size());
    for (const SloshMode& m : modes_) entry.tr.push_back(transition(m.omega, zeta_, dt));
    if (entries_.size() < kMaxEntries) {
      entries_.push_back(std::move(entry));
      last_ = entries_.size() - 1;
      return entries_.back().tr;
    }
    scratch_ = std::move(entry);
    last_ = entries_.size();
    return scratch_.tr;
  }

 private:
  struct Entry {
    double dt;  // s
    std::vector<Transition> tr;
  };
  static constexpr std::size_t kMaxEntries = 64;
  const std::vector<SloshMode>& modes_;
  double zeta_;
  std::vector<Entry> entries_;
  Entry scratch_{0.0, {}};
  std::size_t last_ = 0;
};

// A time at which a_g changes slope or an output is due; output < 0 when none is due.
struct Breakpoint {
  double t = 0.0;   // s
  double a = 0.0;   // m/s^2
  long output = -1;
};

// Merges the record samples with the output times; an output within 1e-9 s of a sample is
// taken at that sample.
std::vector<Breakpoint> breakpoints(const Accelerogram& record, const std::vector<double>& out) {
  constexpr double kTol = 1e-9;  // s
  const std::vector<double>& ts = record.time();
  const std::vector<double>& as = record.accel();
  std::vector<Breakpoint> bp;
  bp.reserve(ts.size() + out.size());
  std::size_t k = 0, j = 0;
  while (k < ts.size() || j < out.size()) {
    if (j < out.size() && k < ts.size() && std::abs(out[j] - ts[k]) <= kTol) {
      bp.push_back({ts[k], as[k], static_cast<long>(j)});
      ++j;
      ++k;
    } else if (j < out.size() && (k == ts.size() || out[j] < ts[k])) {
      const double t = std::min(out[j], record.end_time());
      if (!bp.empty() && t <= bp.back().t) {
        // an output past the last sample (within the tolerance) after it was consumed
        bp.back().output = bp.back().output < 0 ? static_cast<long>(j) : bp.back().output;
      } else {
        bp.push_back({t, record.at(t), static_cast<long>(j)});
      }
      ++j;
    } else {
      bp.push_back({ts[k], as[k], -1});
      ++k;
    }
  }
  return bp;
}

}  // namespace

std::vector<SloshMode> antisymmetric_modes(double length, double depth, int count) {
  assert(length > 0.0 && depth > 0.0);
  std::vector<SloshMode> modes;
  modes.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int j = 0; j < count; ++j) {
    SloshMode m;
    m.n = 2 * j + 1;
    m.k = m.n * std::numbers::pi / length;
    m.omega = sloshing_omega(length, depth, m.n);
    m.participation = 4.0 * std::tanh(m.k * depth) / (m.n * std::numbers::pi);
    modes.push_back(m);
  }
  return modes;
}

double sloshing_omega(double length, double depth, int n) {
  assert(length > 0.0 && depth > 0.0 && n >= 1);
  const double k = n * std::numbers::pi / length;
  return std::sqrt(kGravity * k * std::tanh(k * depth));
}

RunResult run_linear(const TankSpec& tank, const FluidSpec& fluid, const LinearSpec& spec,
                     const GroundMotion& motion, const OutputSpec& output) {
  const Accelerogram& record = motion.horizontal;
  const auto wall_start = std::chrono::steady_clock::now();
  assert(spec.damping_ratio >= 0.0 && spec.modes >= 1 && output.interval > 0.0);
  const double L = tank.length, h = tank.fill_height, rho = fluid.density;
  const double zeta = spec.damping_ratio;
  const std::vector<SloshMode> modes = antisymmetric_modes(L, h, spec.modes);
  const std::size_t nm = modes.size();

  RunResult result;
  result.model = "linear";
  result.status = RunStatus::kSucceeded;

  // output times t_j = t0 + j dt_out up to the record's end (the run_sph() convention)
  const double t0 = record.start_time(), t_end = record.end_time();
  std::size_t n_out = 1;
  if (output.interval > 0.0) {
    n_out = static_cast<std::size_t>(std::floor((t_end - t0 + 1e-9) / output.interval)) + 1;
    while (n_out > 1 && t0 + double(n_out - 1) * output.interval > t_end + 1e-9) --n_out;
    while (t0 + double(n_out) * output.interval <= t_end + 1e-9) ++n_out;
  }
  result.time.resize(n_out);
  for (std::size_t j = 0; j < n_out; ++j) result.time[j] = t0 + double(j) * output.interval;

  result.probes.reserve(output.probes.size());
  std::vector<std::vector<double>> shape(output.probes.size());  // cos(k_n x) per probe
  for (std::size_t p = 0; p < output.probes.size(); ++p) {
    ProbeSeries series;
    series.probe = output.probes[p];
    series.elevation.assign(n_out, 0.0);
    result.probes.push_back(std::move(series));
    shape[p].resize(nm);
    for (std::size_t i = 0; i < nm; ++i) shape[p][i] = std::cos(modes[i].k * output.probes[p].x);
  }
  result.force.assign(n_out, 0.0);
  // pressure gauges: the wall point (x, y) and per mode cos(k_n x) cosh(k_n y) / (k_n tanh(k_n h)
  // cosh(k_n h)), the factor of beta_n'' in the potential's rate (THEORY.md 1.4)
  struct Gauge {
    double x = 0.0, y = 0.0;  // m
    bool roof = false;
    std::vector<double> shape;
  };
  std::vector<Gauge> gauges;
  for (const PressureProbe& probe : output.pressure_probes) {
    PressureSeries series;
    series.probe = probe;
    series.pressure.assign(n_out, 0.0);
    result.pressure_probes.push_back(std::move(series));
    Gauge g;
    g.roof = probe.wall == Wall::kRoof;
    g.x = probe.wall == Wall::kLeft ? 0.0 : probe.wall == Wall::kRight ? L : probe.at;
    g.y = probe.wall == Wall::kLeft || probe.wall == Wall::kRight ? probe.at : 0.0;
    for (const SloshMode& m : modes)
      g.shape.push_back(std::cos(m.k * g.x) *
                        (g.y <= h ? std::cosh(m.k * g.y) / std::cosh(m.k * h) : 1.0) /
                        (m.k * std::tanh(m.k * h)));
    gauges.push_back(std::move(g));
  }
  LoadSeries& loads = result.loads;
  loads.moment_ebp.assign(n_out, 0.0);
  loads.moment_ibp.assign(n_out, 0.0);
  loads.roof_force.assign(n_out, 0.0);
  loads.filter =
      "linear potential theory (THEORY.md 1.4): p = rho g (h - y) - rho a_g (x - L/2) - rho "
      "dphi/dt, below the still level; above it rho g (eta - (y - h)) where positive; no roof "
      "contact (roof gauges and roof force 0)";
  if (motion.vertical)
    loads.filter +=
        "; vertical shaking adds only the rigid rho a_v (h - y): the parametric (Mathieu) "
        "sloshing it can drive is ignored (THEORY.md 3.4)";
  // per-mode moment factors of beta_n'' (N m/m per m/s^2): the walls' (2 rho / k^2) h_n with
  // h_n = h [1 - (cosh kh - 1)/(kh sinh kh)], the bottom's 2 rho / (k^3 sinh kh) (THEORY.md 1.4;
  // docs/loads.md derives both)
  std::vector<double> ebp_weight(nm), bottom_weight(nm);
  for (std::size_t i = 0; i < nm; ++i) {
    const double k = modes[i].k, kh = k * h;
    ebp_weight[i] = 2.0 * rho / (k * k) * h * (1.0 - (std::cosh(kh) - 1.0) / (kh * std::sinh(kh)));
    bottom_weight[i] = 2.0 * rho / (k * k * k * std::sinh(kh));
  }
  result.diagnostics.kinetic_energy.assign(n_out, 0.0);
  result.diagnostics.mass_initial = rho * L * h;
  result.diagnostics.mass_final = rho * L * h;

  // per-mode factors: force weight 2/k^2 (THEORY.md 1.4) and the kinetic energy per beta'^2,
  // rho L / (4 k tanh(k h)) from (rho/2) int phi eta_t dx at the surface
  std::vector<double> force_weight(nm), energy_weight(nm), beta(nm, 0.0), rate(nm, 0.0),
      modal_accel(nm, 0.0);
  for (std::size_t i = 0; i < nm; ++i) {
    force_weight[i] = 2.0 / (modes[i].k * modes[i].k);
    energy_weight[i] = rho * L / (4.0 * modes[i].k * std::tanh(modes[i].k * h));
  }

  // records the modal state at one output time; false when it is no longer finite
  auto record_output = [&](std::size_t j, double a) {
    double modal_force = 0.0, energy = 0.0, modal_ebp = 0.0, modal_bottom = 0.0;
    for (std::size_t i = 0; i < nm; ++i) {
      const double w = modes[i].omega;
      const double accel = modes[i].participation * a - 2.0 * zeta * w * rate[i] - w * w * beta[i];
      modal_force += force_weight[i] * accel;
      modal_ebp += ebp_weight[i] * accel;
      modal_bottom += bottom_weight[i] * accel;
      energy += energy_weight[i] * rate[i] * rate[i];
      modal_accel[i] = accel;
    }
    result.force[j] = rho * (L * h * a - modal_force);
    // overturning moments about (L/2, 0): the rigid part rho a L h^2/2 (walls) and rho a L^3/12
    // (bottom), less the modal parts
    loads.moment_ebp[j] = rho * a * L * h * h / 2.0 - modal_ebp;
    loads.moment_ibp[j] = loads.moment_ebp[j] + rho * a * L * L * L / 12.0 - modal_bottom;
    const double a_v = motion.vertical ? motion.vertical->at(result.time[j]) : 0.0;  // m/s^2
    for (std::size_t g = 0; g < gauges.size(); ++g) {
      const Gauge& gauge = gauges[g];
      double dynamic = 0.0;
      for (std::size_t i = 0; i < nm; ++i) dynamic += gauge.shape[i] * modal_accel[i];
      // below the still level the linear pressure; above it the same carried up
      // hydrostatically from the still level (rho g eta there), where positive
      const double pressure = rho * (kGravity + a_v) * (h - gauge.y) -
                              rho * a * (gauge.x - 0.5 * L) - rho * dynamic;
      result.pressure_probes[g].pressure[j] =
          gauge.roof ? 0.0 : gauge.y <= h ? pressure : std::max(0.0, pressure);
    }
    result.diagnostics.kinetic_energy[j] = energy;
    bool finite = std::isfinite(result.force[j]);
    for (std::size_t p = 0; p < shape.size(); ++p) {
      double eta = 0.0;
      for (std::size_t i = 0; i < nm; ++i) eta += beta[i] * shape[p][i];
      result.probes[p].elevation[j] = eta;
      finite = finite && std::isfinite(eta);
    }
    return finite;
  };

  const std::vector<Breakpoint> bp = breakpoints(record, result.time);
  TransitionCache cache(modes, zeta);
  std::size_t last_output = 0;
  bool ok = true;
  for (std::size_t b = 0; b < bp.size() && ok; ++b) {
    // advance every mode exactly over the ramp from the previous breakpoint
    const double dt = b > 0 ? bp[b].t - bp[b - 1].t : 0.0;
    if (dt > 0.0) {
      const std::vector<Transition>& tr = cache.get(dt);
      for (std::size_t i = 0; i < nm; ++i) {
        const double p = modes[i].participation;
        exact_step(tr[i], modes[i].omega, zeta, dt, p * bp[b - 1].a, p * bp[b].a, beta[i],
                   rate[i]);
      }
      ++result.diagnostics.steps;
    }
    if (bp[b].output >= 0) {
      last_output = static_cast<std::size_t>(bp[b].output);
      ok = record_output(last_output, bp[b].a);
    }
  }

  if (!ok) {
    result.status = RunStatus::kDiverged;
    result.reason = "non-finite modal response at t = " + std::to_string(result.time[last_output]) +
                    " s (non-finite acceleration record?)";
  }
  const std::size_t kept = ok ? last_output + 1 : std::max<std::size_t>(last_output, 1);
  result.time.resize(kept);
  result.force.resize(kept);
  result.diagnostics.kinetic_energy.resize(kept);
  for (ProbeSeries& series : result.probes) series.elevation.resize(kept);
  for (PressureSeries& series : result.pressure_probes) series.pressure.resize(kept);
  for (auto* series : {&loads.moment_ebp, &loads.moment_ibp, &loads.roof_force})
    series->resize(kept);
  result.end_time = result.time.back();

  compute_peaks(result);
  result.diagnostics.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

double linear_free_decay(double length, double depth, double theta, double zeta, int modes,
                         double x, double t) {
  // beta_n(0) = 4 theta / (L k_n^2), beta_n'(0) = 0 (THEORY.md 1.3), so beta_n(t) = a11 beta_n(0)
  double eta = 0.0;
  for (const SloshMode& m : antisymmetric_modes(length, depth, modes)) {
    const double beta0 = 4.0 * theta / (length * m.k * m.k);
    eta += transition(m.omega, zeta, t).a11 * beta0 * std::cos(m.k * x);
  }
  return eta;
}

double spectral_acceleration(const Accelerogram& record, double period, double zeta) {
  assert(period > 0.0 && zeta >= 0.0 && zeta < 1.0);
  const double omega = 2.0 * std::numbers::pi / period;
  const std::vector<double>& t = record.time();
  const std::vector<double>& a = record.accel();
  double x = 0.0, v = 0.0, peak = 0.0;
  Transition tr;
  double tr_dt = -1.0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const double dt = t[k + 1] - t[k];
    if (std::abs(dt - tr_dt) > 1e-13 * dt) {
      tr = transition(omega, zeta, dt);
      tr_dt = dt;
    }
    exact_step(tr, omega, zeta, dt, a[k], a[k + 1], x, v);
    peak = std::max(peak, std::abs(x));
  }
  // free vibration after the record: the peak may come after the last sample
  const double dt_free = period / 50.0;
  const Transition free = transition(omega, zeta, dt_free);
  const double last = a.empty() ? 0.0 : a.back();
  for (int k = 0; k < 250; ++k) {
    exact_step(free, omega, zeta, dt_free, k == 0 ? last : 0.0, 0.0, x, v);
    peak = std::max(peak, std::abs(x));
  }
  return omega * omega * peak;
}

}  // namespace slosh::core
