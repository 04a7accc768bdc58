// The fully nonlinear potential-flow model (potential_model.hpp): the surface conditions of
// Frandsen (2004, J. Comput. Phys. 196, 53-87, section 2) in terms of the surface elevation eta
// and the surface potential Phi(x, t) = phi(x, eta(x, t), t) (the form of Zakharov 1968, J.
// Appl. Mech. Tech. Phys. 9, 190-194), with W = phi_z at the surface:
//   eta_t = W (1 + eta_x^2) - eta_x Phi_x                                     (kinematic)
//   Phi_t = -g_eff eta - a_g x' - Phi_x^2 / 2 + W^2 (1 + eta_x^2) / 2 - mu (Phi - mean Phi)
//                                                                              (dynamic)
// x' = x - L/2 (the origin only shifts the Bernoulli constant), g_eff = g + a_v. W comes from
// Laplace's equation on the sigma-transformed domain (sigma_laplace.hpp), solved at every RK4
// stage; eta_x and Phi_x are central differences with the even reflection at the walls.

#include "slosh/core/potential_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "slosh/core/linear_model.hpp"
#include "potential/sigma_laplace.hpp"

namespace slosh::core {

double potential_time_step(const TankSpec& tank, const PotentialSpec& spec) {
  const double dx = tank.length / spec.cells_x;
  return spec.cfl * dx / std::sqrt(kGravity * tank.fill_height);
}

double laminar_damping_ratio(const TankSpec& tank, const FluidSpec& fluid) {
  const double L = tank.length, h = tank.fill_height;
  const double nu = fluid.viscosity / fluid.density;
  const double k = std::numbers::pi / L;
  const double w = sloshing_omega(L, h, 1);
  const double s2 = std::sinh(2.0 * k * h);
  return std::sqrt(nu / (2.0 * w)) * (k / s2 + (1.0 / L) * (1.0 - 2.0 * k * h / s2)) +
         2.0 * nu * k * k / w;
}

double potential_damping_rate(const TankSpec& tank, double damping_ratio) {
  return 2.0 * damping_ratio * sloshing_omega(tank.length, tank.fill_height, 1);
}

namespace {

using Clock = std::chrono::steady_clock;
using Vec = std::vector<double>;

// The model's fixed parameters and the per-stage work: the right-hand side of the surface
// conditions and, at the start of a step, what the outputs and the stopping checks read.
class Model {
 public:
  Model(const TankSpec& tank, const FluidSpec& fluid, const PotentialSpec& spec)
      : nx_(spec.cells_x), ny_(spec.cells_y), L_(tank.length), h_(tank.fill_height),
        rho_(fluid.density), dx_(tank.length / spec.cells_x),
        mu_(potential_damping_rate(tank, spec.damping_ratio)), lap_(nx_, ny_, dx_) {
    w_.assign(nx_ + 1, 0.0);
    phi_x_.assign(nx_ + 1, 0.0);
    surface_t_.assign(nx_ + 1, 0.0);
  }

  int nodes() const { return nx_ + 1; }
  double x(int i) const { return i * dx_; }
  int fold(int i) const { return i < 0 ? -i : (i > nx_ ? 2 * nx_ - i : i); }

  // The rates (eta_t, Phi_t) of the state (eta, Phi) under a_g, g_eff (m/s^2). False when the
  // factorisation fails. Leaves the potential field, W and Phi_x of this state behind.
  bool rates(const Vec& eta, const Vec& phi, double ag, double geff, Vec& eta_t, Vec& phi_t) {
    if (!lap_.factorize(eta, h_)) return false;
    lap_.solve(phi, field_);
    const double mean = trapezoid_mean(phi);
    const Vec& ex = lap_.slope();
    for (int i = 0; i <= nx_; ++i) {
      const double w = lap_.phi_z_surface(field_, i);
      const double px = (phi[fold(i + 1)] - phi[fold(i - 1)]) / (2.0 * dx_);
      const double s2 = 1.0 + ex[i] * ex[i];
      w_[i] = w;
      phi_x_[i] = px;
      eta_t[i] = w * s2 - ex[i] * px;
      phi_t[i] = -geff * eta[i] - ag * (x(i) - 0.5 * L_) - 0.5 * px * px + 0.5 * w * w * s2 -
                 mu_ * (phi[i] - mean);
    }
    return true;
  }

  // What the outputs and the checks read at the state of the last rates() call, with its
  // rates: the time derivative phi_t solves the same Laplace problem (the walls and the bottom
  // do not move in the tank frame) with the surface values phi_t = Phi_t - W eta_t, so one more
  // back-substitution with the same factorisation gives it. Then the Bernoulli pressure
  //   p = -rho (phi_t + |grad phi|^2 / 2 + g_eff z + a_g x')                (tank frame)
  // on the walls gives the base shear F = int p(0, z) dz - int p(L, z) dz (N/m, the force of
  // the walls on the liquid toward +x; trapezoid in sigma, dz = D dsigma), and its normal
  // gradient at the surface the Rayleigh-Taylor figure G_n (PotentialLimits).
  struct Observed {
    double force = 0.0;             // N/m
    double min_normal_gravity = 0;  // m/s^2, min over the surface of G_n
    int min_normal_gravity_node = 0;
    double max_speed = 0.0;         // m/s, at the surface
    double energy = 0.0;            // J/m, kinetic
  };
  Observed observe(const Vec& eta, const Vec& phi, const Vec& eta_t, const Vec& phi_t,
                   double ag, double geff) {
    Observed o;
    for (int i = 0; i <= nx_; ++i) surface_t_[i] = phi_t[i] - w_[i] * eta_t[i];
    lap_.solve(surface_t_, field_t_);
    const double ds = lap_.dsigma();
    const Vec& depth = lap_.depth();
    const Vec& ex = lap_.slope();
    auto pressure = [&](int i, int j) { return this->pressure(i, j, ag, geff); };
    auto wall_load = [&](int i) {
      double s = 0.5 * (pressure(i, 0) + pressure(i, ny_));
      for (int j = 1; j < ny_; ++j) s += pressure(i, j);
      return s * ds * depth[i];
    };
    o.force = wall_load(0) - wall_load(nx_);
    o.min_normal_gravity = geff;
    for (int i = 0; i <= nx_; ++i) {
      // dp/dz one-sided second order in sigma; grad p is normal to the surface (p = 0 there up
      // to the damping pressure), so dp/dn = dp/dz sqrt(1 + eta_x^2)
      const double dpdz = (3.0 * pressure(i, ny_) - 4.0 * pressure(i, ny_ - 1) +
                           pressure(i, ny_ - 2)) / (2.0 * ds * depth[i]);
      const double gn = -dpdz * std::sqrt(1.0 + ex[i] * ex[i]) / rho_;
      if (gn < o.min_normal_gravity) {
        o.min_normal_gravity = gn;
        o.min_normal_gravity_node = i;
      }
      const double u = phi_x_[i] - ex[i] * w_[i];
      o.max_speed = std::max(o.max_speed, std::hypot(u, w_[i]));
    }
    // E = (rho/2) closed integral of phi dphi/dn ds = (rho/2) int Phi eta_t dx (Green's
    // identity; dphi/dn = 0 on the walls and the bottom)
    Vec integrand(nx_ + 1);
    for (int i = 0; i <= nx_; ++i) integrand[i] = phi[i] * eta_t[i];
    o.energy = 0.5 * rho_ * trapezoid_mean(integrand) * L_;
    (void)eta;
    return o;
  }

  // The Bernoulli pressure (Pa, gauge: hydrostatic included) at node (i, j) of the state of
  // the last observe() call (which solved for phi_t):
  //   p = -rho (phi_t + |grad phi|^2 / 2 + g_eff z + a_g x'),   z = -h + sigma_j D_i
  double pressure(int i, int j, double ag, double geff) const {
    const double u = lap_.phi_x(field_, i, j), w = lap_.phi_z(field_, i, j);
    const double z = -h_ + j * lap_.dsigma() * lap_.depth()[i];
    return -rho_ * (field_t_[std::size_t(i) * (ny_ + 1) + j] + 0.5 * (u * u + w * w) +
                    geff * z + ag * (x(i) - 0.5 * L_));
  }

  // The design loads (docs/loads.md, "Sign conventions") at the state of the last observe()
  // call: the overturning moments about (L/2, 0) of the pressure profiles of the wall columns
  // and the bottom row, each linear between its nodes and integrated exactly (so that a
  // hydrostatic field, tilted or not, gives its moments to round-off), and the pressure at
  // each gauge, linear between the nodes of its column or row; a side-wall gauge above the
  // surface is dry and reads 0, as do roof gauges (the model stops out of range when the
  // liquid reaches the roof, so there is no roof load to carry).
  //   M_left = int_0^D0 p(0, y) y dy,  M_right = -int_0^DL p(L, y) y dy,
  //   M_bottom = -int_0^L p(x, 0) (x - L/2) dx,  EBP = M_left + M_right,  IBP = EBP + M_bottom
  void loads(double ag, double geff, const std::vector<PressureProbe>& probes, double& ebp,
             double& ibp, std::vector<double>& gauges) const {
    // int over one cell of (p linear from p0 to p1) (s linear from s0 to s1) ds, length len
    auto cell = [](double p0, double p1, double s0, double s1, double len) {
      return len * (p0 * s0 / 3.0 + (p0 * s1 + p1 * s0) / 6.0 + p1 * s1 / 3.0);
    };
    auto side_moment = [&](int i) {
      const double dy = lap_.dsigma() * lap_.depth()[i];
      double m = 0.0;
      for (int j = 0; j < ny_; ++j)
        m += cell(pressure(i, j, ag, geff), pressure(i, j + 1, ag, geff), j * dy, (j + 1) * dy, dy);
      return m;
    };
    ebp = side_moment(0) - side_moment(nx_);
    double bottom = 0.0;
    for (int i = 0; i < nx_; ++i)
      bottom -= cell(pressure(i, 0, ag, geff), pressure(i + 1, 0, ag, geff), x(i) - 0.5 * L_,
                     x(i + 1) - 0.5 * L_, dx_);
    ibp = ebp + bottom;
    gauges.assign(probes.size(), 0.0);
    for (std::size_t g = 0; g < probes.size(); ++g) {
      const PressureProbe& probe = probes[g];
      if (probe.wall == Wall::kLeft || probe.wall == Wall::kRight) {
        const int i = probe.wall == Wall::kLeft ? 0 : nx_;
        const double q = probe.at / (lap_.dsigma() * lap_.depth()[i]);  // in cells of sigma
        if (q >= double(ny_)) continue;  // above the surface: dry
        const int j = std::clamp(int(q), 0, ny_ - 1);
        const double w = std::max(0.0, q - j);
        gauges[g] = (1.0 - w) * pressure(i, j, ag, geff) + w * pressure(i, j + 1, ag, geff);
      } else if (probe.wall == Wall::kBottom) {
        const double q = std::clamp(probe.at / dx_, 0.0, double(nx_));
        const int i = std::min(int(q), nx_ - 1);
        const double w = q - i;
        gauges[g] = (1.0 - w) * pressure(i, 0, ag, geff) + w * pressure(i + 1, 0, ag, geff);
      }
    }
  }

  double trapezoid_mean(const Vec& f) const {
    double s = 0.5 * (f.front() + f.back());
    for (int i = 1; i < nx_; ++i) s += f[i];
    return s / nx_;
  }

  // eta at x (m from the left wall), linear between nodes
  double elevation_at(const Vec& eta, double xp) const {
    const double q = std::clamp(xp / dx_, 0.0, double(nx_));
    const int i = std::min(int(q), nx_ - 1);
    const double w = q - i;
    return (1.0 - w) * eta[i] + w * eta[i + 1];
  }

 private:
  int nx_, ny_;
  double L_, h_, rho_, dx_;
  double mu_;  // 1/s
  potential::SigmaLaplace lap_;
  Vec field_, field_t_;  // phi and phi_t at the grid nodes (m^2/s, m^2/s^2)
  Vec w_, phi_x_;        // phi_z and Phi_x at the surface nodes (m/s)
  Vec surface_t_;        // phi_t at the surface nodes (m^2/s^2)
};

// The five-point smoothing of Longuet-Higgins & Cokelet (1976, Proc. R. Soc. A 350, 1-26, section
// 5), f_j <- (-f_j-2 + 4 f_j-1 + 10 f_j + 4 f_j+1 - f_j+2) / 16, applied to eta and Phi every
// kFilterInterval of simulated time. Central differences on the surface let a sawtooth of
// wavelength 2 dx grow (measured here at 80 x 20 under El Centro at 0.05 g: the zigzag doubled
// in 0.15 s and tripped the Rayleigh-Taylor stop at 13.6 s); the filter removes it entirely
// (response (10 + 8 cos q - 2 cos 2q) / 16 = 0 at q = k dx = pi) and leaves a resolved mode
// nearly alone (1 - q^4 / 16: 2.4e-7 per application for the first mode at 60 cells). The
// interval is fixed in time, not in steps, so that the result converges with the time step.
// It reproduces cubics exactly, so it is applied to the interior nodes 2..nx-2 only, whose
// stencil lies inside the tank: near a wall under forcing the surface meets the wall at a slope
// (the static tilt -a_g/g), which a reflected stencil would round off.
constexpr double kFilterInterval = 0.02;  // s

void smooth(std::vector<double>& f, std::vector<double>& scratch, int nx) {
  scratch = f;
  for (int i = 2; i <= nx - 2; ++i)
    scratch[i] = (-f[i - 2] + 4.0 * f[i - 1] + 10.0 * f[i] + 4.0 * f[i + 1] - f[i + 2]) / 16.0;
  f.swap(scratch);
}

std::string at_time(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " at t = %.4f s", t);
  return buf;
}

}  // namespace

RunResult run_potential(const TankSpec& tank, const FluidSpec& fluid, const PotentialSpec& spec,
                        const Accelerogram& record, const OutputSpec& output,
                        const RunControl& control, const PotentialStart* start,
                        const Accelerogram* vertical) {
  const Clock::time_point wall_start = Clock::now();
  const double L = tank.length, h = tank.fill_height, rho = fluid.density;
  const double freeboard = tank.height - h;
  Model model(tank, fluid, spec);
  const int n = model.nodes();

  RunResult result;
  result.model = "potential";
  result.status = RunStatus::kSucceeded;

  // output times t_j = t0 + j interval up to the record's end (as run_linear()); the step is
  // the criterion's or the one asked for, shortened so that a whole number of steps fills an
  // interval: samples fall on step ends
  const double t0 = record.start_time(), t_end = record.end_time();
  const double interval = output.interval;
  std::size_t n_out =
      static_cast<std::size_t>(std::floor((t_end - t0 + 1e-9) / interval)) + 1;
  const double dt_asked = spec.dt > 0.0 ? spec.dt : potential_time_step(tank, spec);
  const std::int64_t sub = std::max<std::int64_t>(1, std::llround(std::ceil(interval / dt_asked - 1e-9)));
  const double dt = interval / double(sub);
  const std::int64_t filter_every = std::max<std::int64_t>(1, std::llround(kFilterInterval / dt));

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
  loads.filter =
      "fully nonlinear potential flow (docs/potential.md): the Bernoulli pressure p = -rho "
      "(phi_t + |grad phi|^2/2 + (g + a_v) z + a_g (x - L/2)) at the nodes of the wall columns "
      "and the bottom row, linear between them; a side-wall gauge above the surface reads 0; no "
      "roof contact (the model stops out of range there: roof gauges and roof force 0)";
  std::vector<double> gauges;
  result.time.reserve(n_out);
  result.force.reserve(n_out);
  Diagnostics& diag = result.diagnostics;
  diag.kinetic_energy.reserve(n_out);

  Vec eta(n, 0.0), phi(n, 0.0);
  if (start) {
    eta = start->eta;
    if (!start->phi.empty()) phi = start->phi;
  }
  diag.mass_initial = rho * L * (h + model.trapezoid_mean(eta));

  std::vector<double> snap_times;
  for (double ts : output.snapshot_times) snap_times.push_back(std::clamp(ts, t0, t_end));
  std::sort(snap_times.begin(), snap_times.end());
  std::size_t next_snap = 0;
  auto snapshot = [&](double t, const Vec& before, const Vec& after, double w) {
    Snapshot snap;
    snap.t = t;
    snap.surface.resize(n);
    for (int i = 0; i < n; ++i)
      snap.surface[i] = {model.x(i), h + (1.0 - w) * before[i] + w * after[i]};
    result.snapshots.push_back(std::move(snap));
    ++next_snap;
  };

  Vec k1e(n), k1p(n), k2e(n), k2p(n), k3e(n), k3p(n), k4e(n), k4p(n), te(n), tp(n), before(n);
  auto g_eff = [&](double t) { return kGravity + (vertical ? vertical->at(t) : 0.0); };
  double force_peak = 0.0, force_peak_t = t0;
  const double eps = 1e-9 * interval;
  const std::int64_t total_steps = std::int64_t(n_out - 1) * sub;
  Clock::time_point last_report = wall_start;
  double t = t0;
  std::int64_t step = 0;
  for (;; ++step) {
    t = t0 + double(step) * dt;
    const double ag = record.at(t), ge = g_eff(t);
    // stage 1 at t, which the outputs and the checks read as well
    const bool finite = std::all_of(eta.begin(), eta.end(), [](double v) { return std::isfinite(v); }) &&
                        std::all_of(phi.begin(), phi.end(), [](double v) { return std::isfinite(v); });
    if (!finite || !model.rates(eta, phi, ag, ge, k1e, k1p)) {
      result.status = RunStatus::kDiverged;
      result.reason = std::string(finite ? "the Laplace factorisation failed" : "non-finite surface") +
                      at_time(t);
      break;
    }
    const Model::Observed ob = model.observe(eta, phi, k1e, k1p, ag, ge);
    if (!std::isfinite(ob.force) || !std::isfinite(ob.min_normal_gravity)) {
      result.status = RunStatus::kDiverged;
      result.reason = "non-finite pressure" + at_time(t);
      break;
    }
    // where potential flow with a single-valued surface stops (PotentialLimits)
    {
      char why[200] = "";
      double max_slope = 0.0, min_depth = 1e300, max_eta = -1e300;
      int i_slope = 0, i_depth = 0, i_eta = 0;
      for (int i = 0; i < n; ++i) {
        const double s = std::abs(eta[model.fold(i + 1)] - eta[model.fold(i - 1)]) / (2.0 * L / (n - 1));
        if (s > max_slope) { max_slope = s; i_slope = i; }
        if (h + eta[i] < min_depth) { min_depth = h + eta[i]; i_depth = i; }
        if (eta[i] > max_eta) { max_eta = eta[i]; i_eta = i; }
      }
      if (max_eta >= freeboard)
        std::snprintf(why, sizeof why, "the liquid reaches the roof (eta %.4g m >= freeboard %.4g m at x = %.4g m)",
                      max_eta, freeboard, model.x(i_eta));
      else if (min_depth < PotentialLimits::kMinDepthFraction * h)
        std::snprintf(why, sizeof why, "the bottom is about to be uncovered (depth %.3g m < %.3g of the still depth at x = %.4g m)",
                      min_depth, PotentialLimits::kMinDepthFraction, model.x(i_depth));
      else if (max_slope > PotentialLimits::kMaxSlope)
        std::snprintf(why, sizeof why, "surface slope %.3f above %.3g (the limiting standing wave's 45 degrees) at x = %.4g m",
                      max_slope, PotentialLimits::kMaxSlope, model.x(i_slope));
      else if (ob.min_normal_gravity < PotentialLimits::kMinNormalGravity)
        std::snprintf(why, sizeof why, "the wave is about to overturn: surface normal pressure gradient G_n = %.3g m/s^2 < %.3g (Rayleigh-Taylor) at x = %.4g m",
                      ob.min_normal_gravity, PotentialLimits::kMinNormalGravity,
                      model.x(ob.min_normal_gravity_node));
      if (why[0] != '\0') {
        result.status = RunStatus::kOutOfRange;
        result.reason = std::string(why) + at_time(t);
        break;
      }
    }
    diag.max_speed = std::max(diag.max_speed, ob.max_speed);
    if (std::abs(ob.force) > force_peak) {
      force_peak = std::abs(ob.force);
      force_peak_t = t;
    }
    if (step % sub == 0) {
      result.time.push_back(t);
      for (ProbeSeries& s : result.probes) s.elevation.push_back(model.elevation_at(eta, s.probe.x));
      result.force.push_back(ob.force);
      diag.kinetic_energy.push_back(ob.energy);
      double ebp = 0.0, ibp = 0.0;
      model.loads(ag, ge, output.pressure_probes, ebp, ibp, gauges);
      loads.moment_ebp.push_back(ebp);
      loads.moment_ibp.push_back(ibp);
      loads.roof_force.push_back(0.0);
      for (std::size_t g = 0; g < gauges.size(); ++g)
        result.pressure_probes[g].pressure.push_back(gauges[g]);
    }
    if (step == 0)
      while (next_snap < snap_times.size() && snap_times[next_snap] <= t0 + eps)
        snapshot(t0, eta, eta, 0.0);
    if (step >= total_steps) break;

    // cancellation and progress
    if ((step & 63) == 0) {
      if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
        result.status = RunStatus::kCancelled;
        result.reason = "cancelled";
        break;
      }
      const double elapsed = std::chrono::duration<double>(Clock::now() - wall_start).count();
      if (control.on_progress &&
          std::chrono::duration<double>(Clock::now() - last_report).count() >= control.progress_interval) {
        last_report = Clock::now();
        Progress progress;
        progress.steps = step;
        progress.fraction = total_steps > 0 ? double(step) / double(total_steps) : 1.0;
        progress.sim_time = t;
        progress.steps_per_second = elapsed > 0.0 ? double(step) / elapsed : 0.0;
        progress.eta_seconds = progress.fraction > 0.0 ? elapsed * (1.0 - progress.fraction) / progress.fraction : 0.0;
        control.on_progress(progress);
      }
    }

    // classical RK4 (Frandsen 2004, section 3), a_g and a_v at t, t + dt/2, t + dt
    const double th = t + 0.5 * dt, t1 = t + dt;
    const double agh = record.at(th), ag1 = record.at(std::min(t1, t_end));
    bool ok = true;
    for (int i = 0; i < n; ++i) { te[i] = eta[i] + 0.5 * dt * k1e[i]; tp[i] = phi[i] + 0.5 * dt * k1p[i]; }
    ok = ok && model.rates(te, tp, agh, g_eff(th), k2e, k2p);
    for (int i = 0; i < n; ++i) { te[i] = eta[i] + 0.5 * dt * k2e[i]; tp[i] = phi[i] + 0.5 * dt * k2p[i]; }
    ok = ok && model.rates(te, tp, agh, g_eff(th), k3e, k3p);
    for (int i = 0; i < n; ++i) { te[i] = eta[i] + dt * k3e[i]; tp[i] = phi[i] + dt * k3p[i]; }
    ok = ok && model.rates(te, tp, ag1, g_eff(std::min(t1, t_end)), k4e, k4p);
    if (!ok) {
      result.status = RunStatus::kDiverged;
      result.reason = "the Laplace factorisation failed within the step" + at_time(t);
      break;
    }
    before = eta;
    for (int i = 0; i < n; ++i) {
      eta[i] += dt / 6.0 * (k1e[i] + 2.0 * k2e[i] + 2.0 * k3e[i] + k4e[i]);
      phi[i] += dt / 6.0 * (k1p[i] + 2.0 * k2p[i] + 2.0 * k3p[i] + k4p[i]);
    }
    if ((step + 1) % filter_every == 0) {
      smooth(eta, te, n - 1);
      smooth(phi, te, n - 1);
    }
    // surface snapshots in the step, linear in time between its ends
    while (next_snap < snap_times.size() && snap_times[next_snap] <= t1 + eps)
      snapshot(snap_times[next_snap], before, eta,
               std::clamp((snap_times[next_snap] - t) / dt, 0.0, 1.0));
  }

  diag.steps = step;
  result.end_time = result.time.empty() ? t0 : result.time.back();
  if (result.status != RunStatus::kSucceeded) result.end_time = t;
  diag.mass_final = rho * L * (h + model.trapezoid_mean(eta));
  compute_peaks(result);
  if (force_peak > result.force_max_abs) {
    result.force_max_abs = force_peak;
    result.force_t_max = force_peak_t;
  }
  diag.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return result;
}

}  // namespace slosh::core
