// The fully nonlinear potential-flow model (potential_model.hpp): rest, the static tilt, the
// linear limit against the modal model, the first-mode frequency and its convergence in space
// and time, the finite-amplitude frequency shift of Tadjbakhsh & Keller (1960), the damping term,
// and the stops where potential flow stops. The "[ measured ]" lines print the figures quoted in
// docs/potential.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "slosh/core/linear_model.hpp"
#include "slosh/core/potential_model.hpp"

namespace slosh::core {
namespace {

constexpr double kPi = std::numbers::pi;

// The paper's tank: L = 0.4 m, h = 0.1 m, H = 0.4 m (params.hpp defaults).
TankSpec paper_tank() { return TankSpec{}; }

Accelerogram quiet(double duration, double dt = 0.01) {
  return Accelerogram::uniform(dt, std::vector<double>(std::size_t(std::llround(duration / dt)) + 1, 0.0));
}

// a_g = amplitude sin(2 pi f t) from rest, sampled every 5 ms.
Accelerogram sine(double amplitude, double frequency, double duration) {
  std::vector<double> a;
  for (int k = 0; k * 0.005 <= duration + 1e-12; ++k)
    a.push_back(amplitude * std::sin(2.0 * kPi * frequency * k * 0.005));
  return Accelerogram::uniform(0.005, a);
}

PotentialSpec grid(int nx, int ny, double zeta = 0.0) {
  PotentialSpec s;
  s.cells_x = nx;
  s.cells_y = ny;
  s.damping_ratio = zeta;
  return s;
}

// Probes at every node, so that the first-mode amplitude can be projected out.
OutputSpec node_probes(const TankSpec& tank, int nx, double interval = 0.01) {
  OutputSpec out;
  out.interval = interval;
  for (int i = 0; i <= nx; ++i) {
    std::string name = "n";  // not "n" + to_string(): GCC 12's -Wrestrict false positive
    name += std::to_string(i);
    out.probes.push_back({name, i * tank.length / nx});
  }
  return out;
}

// The first-mode amplitude beta_1(t) = (2/L) int eta cos(k_1 x) dx (trapezoid over the nodes).
std::vector<double> first_mode(const RunResult& r, const TankSpec& tank, int nx) {
  const double k = kPi / tank.length;
  std::vector<double> b(r.time.size(), 0.0);
  for (std::size_t j = 0; j < r.time.size(); ++j) {
    double s = 0.0;
    for (int i = 0; i <= nx; ++i)
      s += (i == 0 || i == nx ? 0.5 : 1.0) * r.probes[i].elevation[j] * std::cos(k * i * tank.length / nx);
    b[j] = 2.0 * s / nx;
  }
  return b;
}

// Circular frequency (rad/s) from the mean spacing of the zero crossings of a series (linear
// interpolation between samples), over all the crossings in it.
double crossing_frequency(const std::vector<double>& t, const std::vector<double>& b) {
  std::vector<double> zc;
  for (std::size_t j = 1; j < b.size(); ++j)
    if ((b[j - 1] > 0.0) != (b[j] > 0.0))
      zc.push_back(t[j - 1] + (t[j] - t[j - 1]) * b[j - 1] / (b[j - 1] - b[j]));
  if (zc.size() < 3) return 0.0;
  return kPi * double(zc.size() - 1) / (zc.back() - zc.front());
}

// The start eta = a cos(k_1 x) at rest.
PotentialStart first_mode_start(const TankSpec& tank, int nx, double a) {
  PotentialStart s;
  for (int i = 0; i <= nx; ++i) s.eta.push_back(a * std::cos(kPi * i / nx));
  (void)tank;
  return s;
}

// The first-mode frequency of a free oscillation of amplitude a on an nx x ny grid.
double free_frequency(const TankSpec& tank, int nx, int ny, double a, double duration) {
  const PotentialStart start = first_mode_start(tank, nx, a);
  const RunResult r = run_potential(tank, FluidSpec{}, grid(nx, ny), quiet(duration),
                                    node_probes(tank, nx), {}, &start);
  EXPECT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  return crossing_frequency(r.time, first_mode(r, tank, nx));
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// ---------------------------------------------------------------------------------------------

TEST(PotentialModel, RestStaysAtRest) {
  const TankSpec tank = paper_tank();
  OutputSpec out = node_probes(tank, 20);
  const RunResult r = run_potential(tank, FluidSpec{}, grid(20, 5), quiet(2.0), out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  EXPECT_EQ(r.model, "potential");
  ASSERT_EQ(r.time.size(), 201u);
  for (const ProbeSeries& s : r.probes) EXPECT_LT(max_abs(s.elevation), 1e-14);
  // the hydrostatic wall loads cancel; 1e-9 N/m is round-off of 49 N/m per wall
  EXPECT_LT(max_abs(r.force), 1e-9);
  EXPECT_DOUBLE_EQ(r.diagnostics.mass_initial, 40.0);
}

// At rest the loads are the hydrostatic field: a gauge reads rho g (h - y) (the field is linear
// in y, which the interpolation between nodes reproduces), a gauge above the surface reads 0,
// and the moments cancel by symmetry (each wall carries rho g h^3 / 6 = 1.63 N m/m; 1e-9 is
// round-off of that).
TEST(PotentialModel, LoadsAtRestAreHydrostatic) {
  const TankSpec tank = paper_tank();
  OutputSpec out;
  out.probes = {{"left", 0.0}};
  out.pressure_probes = {{"wall_low", Wall::kLeft, 0.013}, {"wall_high", Wall::kRight, 0.07},
                         {"dry", Wall::kLeft, 0.15}, {"bottom", Wall::kBottom, 0.123},
                         {"roof", Wall::kRoof, 0.2}};
  const RunResult r = run_potential(tank, FluidSpec{}, grid(20, 5), quiet(1.0), out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  ASSERT_EQ(r.pressure_probes.size(), 5u);
  const double rho_g = 1000.0 * kGravity;
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    EXPECT_NEAR(r.pressure_probes[0].pressure[k], rho_g * (0.1 - 0.013), 1e-9);
    EXPECT_NEAR(r.pressure_probes[1].pressure[k], rho_g * (0.1 - 0.07), 1e-9);
    EXPECT_EQ(r.pressure_probes[2].pressure[k], 0.0);
    EXPECT_NEAR(r.pressure_probes[3].pressure[k], rho_g * 0.1, 1e-9);
    EXPECT_EQ(r.pressure_probes[4].pressure[k], 0.0);
  }
  ASSERT_EQ(r.loads.moment_ebp.size(), r.time.size());
  ASSERT_EQ(r.loads.roof_force.size(), r.time.size());
  EXPECT_LT(max_abs(r.loads.moment_ebp), 1e-9);
  EXPECT_LT(max_abs(r.loads.moment_ibp), 1e-9);
  EXPECT_EQ(max_abs(r.loads.roof_force), 0.0);
  EXPECT_FALSE(r.loads.filter.empty());
}

// Under a constant a_g the damped liquid settles on the tilted surface eta = -(a/g)(x - L/2)
// with the base shear rho L h a, exactly (THEORY.md 1.3 static check): the equilibrium of the
// discrete dynamic condition is g eta + a x' = 0 node by node, and the trapezoid rule integrates
// the then linear wall pressure exactly. Residual: the decay e^{-zeta omega_1 t} of the start.
TEST(PotentialModel, ConstantAccelerationTiltsTheSurface) {
  const TankSpec tank = paper_tank();
  const double a = 0.1;  // m/s^2: eta at the walls 2 mm
  std::vector<double> acc(801, a);
  const Accelerogram rec = Accelerogram::uniform(0.01, acc);
  OutputSpec out = node_probes(tank, 20);
  const RunResult r = run_potential(tank, FluidSpec{}, grid(20, 5, 0.5), rec, out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  // the discrete kinematic condition conserves the volume only to O(dx^2) (the trapezoid of
  // eta_t is not exactly zero): the mean level may drift by a few 1e-8 m during the transient
  double mean = 0.0;
  for (int i = 0; i <= 20; ++i) mean += (i == 0 || i == 20 ? 0.5 : 1.0) * r.probes[i].elevation.back() / 20;
  EXPECT_LT(std::abs(mean), 2e-7);
  std::printf("[ measured ] static tilt: mean level drift %.3g m\n", mean);
  for (int i = 0; i <= 20; ++i) {
    const double x = i * tank.length / 20;
    EXPECT_NEAR(r.probes[i].elevation.back() - mean, -(a / kGravity) * (x - 0.5 * tank.length), 1e-9) << x;
  }
  EXPECT_NEAR(r.force.back(), 1000.0 * tank.length * tank.fill_height * a, 1e-5);
  EXPECT_GT(r.probes[0].elevation.back(), 0.0);  // piled up on the left wall for a_g > 0
}

// The loads of the static tilt, exactly: the field is hydrostatic under the tilted surface,
// p = rho g (D(x) - y) with D(x) = h - (a/g)(x - L/2), so each side wall carries rho g D^3 / 6
// and EBP = (rho g / 6)(D0^3 - DL^3) = rho a L h^2 / 2 + rho a^3 L^3 / (24 g^2) (the linear
// model's rigid term and its cubic correction); the bottom adds rho a L^3 / 12, IBP's rigid
// term. The moments integrate profiles linear between nodes exactly, so what remains is the
// settling's residue e^{-zeta omega_1 t} (the tilt's 1e-9 m above) and the mean level's drift
// (below 2e-7 m above): a level raised by d adds rho g d to every gauge (2e-3 Pa) and
// rho a L h d to EBP (the walls' depths D0, DL both grow by d; 8e-7 N m/m).
TEST(PotentialModel, StaticTiltLoadsAreTheTiltedHydrostaticField) {
  const TankSpec tank = paper_tank();
  const double a = 0.1, L = tank.length, h = tank.fill_height, rho = 1000.0;
  const Accelerogram rec = Accelerogram::uniform(0.01, std::vector<double>(801, a));
  OutputSpec out;
  out.probes = {{"left", 0.0}};
  out.pressure_probes = {{"left", Wall::kLeft, 0.02}, {"right", Wall::kRight, 0.02},
                         {"bottom", Wall::kBottom, 0.05}};
  const RunResult r = run_potential(tank, FluidSpec{}, grid(20, 5, 0.5), rec, out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  const double d0 = h + a * L / (2.0 * kGravity), dl = h - a * L / (2.0 * kGravity);
  const double ebp = rho * kGravity / 6.0 * (d0 * d0 * d0 - dl * dl * dl);
  EXPECT_NEAR(ebp, rho * a * L * h * h / 2.0 + rho * a * a * a * L * L * L / (24.0 * kGravity * kGravity),
              1e-12);
  const double level = 2e-7;  // m, the drift bound of ConstantAccelerationTiltsTheSurface
  EXPECT_NEAR(r.loads.moment_ebp.back(), ebp, rho * a * L * h * level);
  EXPECT_NEAR(r.loads.moment_ibp.back(), ebp + rho * a * L * L * L / 12.0, rho * a * L * h * level);
  EXPECT_GT(r.loads.moment_ebp.back(), 0.0);  // counter-clockwise for a_g > 0 (docs/loads.md)
  const double depth_at = [&](double x) { return h - (a / kGravity) * (x - 0.5 * L); }(0.05);
  const double drift = rho * kGravity * level;  // Pa
  EXPECT_NEAR(r.pressure_probes[0].pressure.back(), rho * kGravity * (d0 - 0.02), drift);
  EXPECT_NEAR(r.pressure_probes[1].pressure.back(), rho * kGravity * (dl - 0.02), drift);
  EXPECT_NEAR(r.pressure_probes[2].pressure.back(), rho * kGravity * depth_at, drift);
}

// Small amplitude: the linear modal model (THEORY.md section 1, which agrees with linear_ref.py to
// 3e-9 of the peak, test_linear_model.cpp) within 1 % of the peak (issue 14), both undamped,
// the modal sum to 400 modes so that its truncation (0.8 % of the quasi-static tilt at 25) does
// not count. At 41 um the nonlinear part is k a ~ 3e-4 of the response; what remains is the grid
// error, second order: 2.0 % at 40 x 10, 0.97 % at 60 x 15, 0.59 % at 80 x 20 (the frequency
// error of the higher modes accumulating as phase over the 10 s).
TEST(PotentialModel, SmallAmplitudeMatchesLinearModel) {
  const TankSpec tank = paper_tank();
  const Accelerogram rec = sine(4.9e-4, 0.9 * 1.1313, 10.0);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.0}, {"quarter", 0.1}, {"right", 0.4}};
  out.pressure_probes = {{"wall", Wall::kLeft, 0.06}, {"bottom", Wall::kBottom, 0.05}};
  const RunResult p = run_potential(tank, FluidSpec{}, grid(80, 20), rec, out);
  const RunResult l = run_linear(tank, FluidSpec{}, LinearSpec{0.0, 400}, rec, out);
  ASSERT_EQ(p.status, RunStatus::kSucceeded) << p.reason;
  ASSERT_EQ(p.time.size(), l.time.size());
  for (std::size_t q = 0; q < out.probes.size(); ++q) {
    const double peak = max_abs(l.probes[q].elevation);
    double diff = 0.0;
    for (std::size_t k = 0; k < p.time.size(); ++k)
      diff = std::max(diff, std::abs(p.probes[q].elevation[k] - l.probes[q].elevation[k]));
    std::printf("[ measured ] small amplitude, %s: peak %.4g m, max |potential - linear| = %.3g of it\n",
                out.probes[q].name.c_str(), peak, diff / peak);
    EXPECT_LT(diff, 0.01 * max_abs(l.probes[0].elevation)) << out.probes[q].name;
  }
  const double f_peak = max_abs(l.force);
  double f_diff = 0.0;
  for (std::size_t k = 0; k < p.time.size(); ++k) f_diff = std::max(f_diff, std::abs(p.force[k] - l.force[k]));
  std::printf("[ measured ] small amplitude base shear: peak %.4g N/m, max |difference| = %.3g of it\n",
              f_peak, f_diff / f_peak);
  EXPECT_LT(f_diff, 0.01 * f_peak);

  // the loads: the moments and the dynamic part of the wall pressures (p - rho g (h - y))
  // against the linear model's exact modal sums (docs/loads.md), within 1 % of their peaks: the
  // same grid error as the elevations and the base shear (the loads integrate the same
  // pressures, linear between nodes, whose own error is of the order of dsigma^2 times the
  // curvature of the dynamic profile, below 1e-3 here)
  auto compare = [&](const char* what, const std::vector<double>& a, const std::vector<double>& b,
                     double hydrostatic) {
    double peak = 0.0, diff = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      peak = std::max(peak, std::abs(b[k] - hydrostatic));
      diff = std::max(diff, std::abs(a[k] - b[k]));
    }
    std::printf("[ measured ] small amplitude %s: dynamic peak %.4g, max |potential - linear| = %.3g of it\n",
                what, peak, diff / peak);
    EXPECT_GT(peak, 0.0) << what;
    EXPECT_LT(diff, 0.01 * peak) << what;
  };
  compare("EBP moment (N m/m)", p.loads.moment_ebp, l.loads.moment_ebp, 0.0);
  compare("IBP moment (N m/m)", p.loads.moment_ibp, l.loads.moment_ibp, 0.0);
  compare("wall gauge at 0.06 m (Pa)", p.pressure_probes[0].pressure, l.pressure_probes[0].pressure,
          1000.0 * kGravity * 0.04);
  compare("bottom gauge at 0.05 m (Pa)", p.pressure_probes[1].pressure, l.pressure_probes[1].pressure,
          1000.0 * kGravity * 0.1);
}

// The linear first-mode frequency converges at second order in the grid (central differences in
// x and sigma), measured on the free oscillation eta = a cos(k_1 x) of 10 um, each grid twice
// the previous in both directions. The observed order must be 2 within 0.4 (the x and sigma
// errors, each second order, mix with different constants before the asymptotic range), and the
// error at 40 x 10 below 1e-3 (measured 5.2e-4).
TEST(PotentialModel, FrequencyConvergesAtSecondOrderInSpace) {
  const TankSpec tank = paper_tank();
  const double w1 = sloshing_omega(tank.length, tank.fill_height, 1);
  const double e20 = free_frequency(tank, 20, 5, 1e-5, 6.0) / w1 - 1.0;
  const double e40 = free_frequency(tank, 40, 10, 1e-5, 6.0) / w1 - 1.0;
  const double e80 = free_frequency(tank, 80, 20, 1e-5, 6.0) / w1 - 1.0;
  const double p1 = std::log2(e20 / e40), p2 = std::log2(e40 / e80);
  std::printf("[ measured ] first-mode frequency error: 20x5 %.3e, 40x10 %.3e, 80x20 %.3e; order %.2f, %.2f\n",
              e20, e40, e80, p1, p2);
  EXPECT_LT(std::abs(e40), 1e-3);
  EXPECT_NEAR(p1, 2.0, 0.4);
  EXPECT_NEAR(p2, 2.0, 0.4);
}

// Classical RK4 is fourth order in time: on a nonlinear free oscillation (a = 2 cm, 20 x 5) the
// differences between successive halvings of the step fall 16-fold. The observed order must be 4
// within 0.5 (a pre-asymptotic margin; second order, what a wrong stage would give, fails).
TEST(PotentialModel, TimeStepConvergesAtFourthOrder) {
  const TankSpec tank = paper_tank();
  std::vector<double> end;
  for (double dt : {0.02, 0.01, 0.005, 0.0025}) {
    PotentialSpec s = grid(20, 5);
    s.dt = dt;
    const PotentialStart start = first_mode_start(tank, 20, 0.02);
    OutputSpec out;
    out.interval = 0.02;
    out.probes = {{"left", 0.0}};
    const RunResult r = run_potential(tank, FluidSpec{}, s, quiet(2.0, 0.02), out, {}, &start);
    ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
    end.push_back(r.probes[0].elevation.back());
  }
  const double d1 = std::abs(end[0] - end[1]), d2 = std::abs(end[1] - end[2]), d3 = std::abs(end[2] - end[3]);
  const double p1 = std::log2(d1 / d2), p2 = std::log2(d2 / d3);
  std::printf("[ measured ] time-step self-convergence: differences %.3g, %.3g, %.3g m; order %.2f, %.2f\n",
              d1, d2, d3, p1, p2);
  EXPECT_NEAR(p1, 4.0, 0.5);
  EXPECT_NEAR(p2, 4.0, 0.5);
}

// Free standing waves of finite amplitude: the frequency shift of Tadjbakhsh & Keller (1960, JFM
// 8, 442-451; THEORY.md section 5), omega = omega_1 [1 + (k a)^2 w2], w2 = (9 T^-4 - 12 T^-2 - 3
// - 2 T^2) / 64, T = tanh(k h): +0.264 (hardening) at h/L = 0.25. The shift is measured against
// the same grid's 10 um oscillation, which removes the grid's linear frequency error (5e-4), from
// the start eta = a cos(k x) at rest, at a = 1 and 2 cm (k a = 0.079, 0.157, a/h = 0.1, 0.2).
// The third-order result is the a^2 term of the shift; the next term, a^4, is not small here
// (measured -4.7 % of the shift at 1 cm), so both are fitted, shift = c2 a^2 + c4 a^4, and c2 is
// compared with k^2 w2 = 16.29 1/m^2. Tolerance 6 %: the measured frequency over 40, 60 and 80 s
// gives c2 = 15.69, 16.12, 15.80 (the second-order free modes that the start excites beat with
// the first mode, by up to 3 %), and the grid error at 40 x 10, second order, is about -3 %
// (80 x 20 over 80 s: 16.28, within 0.1 %). The raw shift at 1 cm is checked against
// (k a)^2 w2 within 10 % (its measured a^4 part, 4.7 %, and the same 3 % + 3 %).
TEST(PotentialModel, FiniteAmplitudeFrequencyShiftOfTadjbakhshKeller) {
  const TankSpec tank = paper_tank();
  const double k = kPi / tank.length, T = std::tanh(k * tank.fill_height);
  const double w2 = (9.0 / std::pow(T, 4) - 12.0 / (T * T) - 3.0 - 2.0 * T * T) / 64.0;
  const double duration = 40.0;
  const double w0 = free_frequency(tank, 40, 10, 1e-5, duration);
  const double a1 = 0.01, a2 = 0.02;
  const double s1 = free_frequency(tank, 40, 10, a1, duration) / w0 - 1.0;
  const double s2 = free_frequency(tank, 40, 10, a2, duration) / w0 - 1.0;
  const double c4 = (s2 - s1 * (a2 * a2) / (a1 * a1)) / (a2 * a2 * a2 * a2 - a1 * a1 * a2 * a2);
  const double c2 = (s1 - c4 * std::pow(a1, 4)) / (a1 * a1);
  std::printf("[ measured ] Tadjbakhsh-Keller: shift at 1 cm %.4e (theory %.4e), at 2 cm %.4e (theory "
              "%.4e); fitted c2 = %.3f 1/m^2 (theory k^2 w2 = %.3f), c4 = %.4g 1/m^4\n",
              s1, (k * a1) * (k * a1) * w2, s2, (k * a2) * (k * a2) * w2, c2, k * k * w2, c4);
  EXPECT_NEAR(c2, k * k * w2, 0.06 * k * k * w2);
  EXPECT_NEAR(s1, (k * a1) * (k * a1) * w2, 0.10 * (k * a1) * (k * a1) * w2);
  EXPECT_GT(s2, s1);  // hardening at h/L = 0.25 (below the critical depth 0.337)
}

// The damping term -mu (Phi - mean Phi), mu = 2 zeta omega_1, gives the first mode the damping
// ratio zeta (potential_damping_rate()): measured by the logarithmic decrement of beta_1 over
// 8 periods at small amplitude. Tolerance 2 %: the grid's frequency error (5e-4) and the sampled
// peaks (0.01 s in 0.88 s periods) are far below it; a factor-two error in mu fails.
TEST(PotentialModel, DampingTermGivesTheFirstModeDampingRatio) {
  const TankSpec tank = paper_tank();
  const double zeta = 0.02;
  const PotentialStart start = first_mode_start(tank, 40, 1e-5);
  const RunResult r = run_potential(tank, FluidSpec{}, grid(40, 10, zeta), quiet(8.0 * 0.8839 + 0.2),
                                    node_probes(tank, 40, 0.001), {}, &start);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  const std::vector<double> b = first_mode(r, tank, 40);
  // positive peaks of beta_1
  std::vector<double> peaks;
  for (std::size_t j = 1; j + 1 < b.size(); ++j)
    if (b[j] > b[j - 1] && b[j] >= b[j + 1] && b[j] > 0.0) peaks.push_back(b[j]);
  ASSERT_GE(peaks.size(), 8u);
  const double n = double(peaks.size() - 1);
  const double delta = std::log(peaks.front() / peaks.back()) / n;
  const double measured = delta / std::sqrt(4.0 * kPi * kPi + delta * delta);
  std::printf("[ measured ] damping ratio from the log decrement: %.5f (asked %.5f)\n", measured, zeta);
  EXPECT_NEAR(measured, zeta, 0.02 * zeta);
}

// THEORY.md section 4, table: 0.113 % for the paper's tank in water (2-D, clean surface).
TEST(PotentialModel, LaminarDampingOfThePaperTank) {
  const double zeta = laminar_damping_ratio(paper_tank(), FluidSpec{});
  EXPECT_NEAR(zeta, 0.00113, 0.000005);
}

// Resonant forcing far beyond linear theory (1 m/s^2 at f_1: the linear steady state would be
// 0.5 m on 0.1 m of water) steepens the wave past the limits within the first two periods: the
// run ends out_of_range with the reason and the time, keeping the series until then, and is not
// diverged.
TEST(PotentialModel, ViolentForcingStopsOutOfRange) {
  const TankSpec tank = paper_tank();
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}};
  const RunResult r = run_potential(tank, FluidSpec{}, grid(40, 10), sine(1.0, 1.1313, 10.0), out);
  ASSERT_EQ(r.status, RunStatus::kOutOfRange) << r.reason;
  EXPECT_NE(r.reason.find(" at t = "), std::string::npos) << r.reason;
  EXPECT_GT(r.end_time, 0.5);
  EXPECT_LT(r.end_time, 2.0 * 0.8839);
  ASSERT_FALSE(r.time.empty());
  EXPECT_LE(r.time.back(), r.end_time + 1e-12);
  EXPECT_EQ(r.probes[0].elevation.size(), r.time.size());
  EXPECT_EQ(r.force.size(), r.time.size());
  EXPECT_GT(r.probes[0].peak.max, 0.02);  // a real wave was computed before the stop
  for (double e : r.probes[0].elevation) EXPECT_TRUE(std::isfinite(e));
}

// A low roof: 2 cm of freeboard, moderate resonant forcing; the wave reaches the roof before it
// steepens past the other limits.
TEST(PotentialModel, RoofContactStopsOutOfRange) {
  TankSpec tank = paper_tank();
  tank.height = 0.12;
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.0}};
  const RunResult r = run_potential(tank, FluidSpec{}, grid(40, 10), sine(0.2, 1.1313, 10.0), out);
  ASSERT_EQ(r.status, RunStatus::kOutOfRange) << r.reason;
  EXPECT_NE(r.reason.find("roof"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace slosh::core
