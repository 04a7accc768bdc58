// Design loads (wall_loads.hpp, run.hpp, linear_model.hpp; docs/loads.md) against what is known
// exactly: the hydrostatic field at rest, the tilted hydrostatic field of a constant horizontal
// acceleration, the scaled field of a constant vertical one, and linear potential theory under
// small harmonic forcing. Each tolerance is derived beside its test; measured figures are
// printed as "[ measured ]" lines (docs/accuracy.md, docs/loads.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "records.hpp"
#include "slosh/core/accelerogram.hpp"
#include "slosh/core/isa.hpp"
#include "slosh/core/kernel.hpp"
#include "slosh/core/linear_model.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/run.hpp"
#include "slosh/core/series.hpp"
#include "slosh/core/sph.hpp"
#include "slosh/core/wall_loads.hpp"

namespace slosh::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 1000.0;  // kg/m^3, FluidSpec's default

// The numerics of the "fast" preset (api/src/job.cpp) at particles_x across: Wendland C2 at
// beta 3, symplectic with the automatic step, settled 0.5 s, the hydrostatic density diffusion
// (delta 0.1, Fourtakas et al. 2019).
NumericsSpec fast_numerics(int particles_x = 30) {
  NumericsSpec n;
  n.kernel = KernelType::kWendlandC2;
  n.integrator = Integrator::kSymplectic;
  n.time_step = TimeStepMode::kAuto;
  n.particles_x = particles_x;
  n.beta = 3.0;
  n.settle_time = 0.5;
  n.density_diffusion = 0.1;
  n.diffusion_form = DiffusionForm::kFourtakas;
  return n;
}

using test::record_of;

// A (1 - cos)/2 ramp from 0 to a over [0, ramp], then a.
Accelerogram ramp_record(double a, double ramp, double duration) {
  return record_of(duration, [=](double t) {
    return t < ramp ? 0.5 * a * (1.0 - std::cos(kPi * t / ramp)) : a;
  });
}

// Mean of a series over the samples with t0 <= t <= t1.
double mean_over(const std::vector<double>& time, const std::vector<double>& v, double t0,
                 double t1) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < time.size() && k < v.size(); ++k)
    if (time[k] >= t0 - 1e-9 && time[k] <= t1 + 1e-9) {
      sum += v[k];
      ++n;
    }
  return n ? sum / n : 0.0;
}

std::vector<PressureProbe> side_gauges(const std::vector<double>& heights) {
  std::vector<PressureProbe> g;
  for (double y : heights) {
    char name[32];
    std::snprintf(name, sizeof name, "left_%.0fmm", 1e3 * y);
    g.push_back({name, Wall::kLeft, y});
    std::snprintf(name, sizeof name, "right_%.0fmm", 1e3 * y);
    g.push_back({name, Wall::kRight, y});
  }
  return g;
}

// ---------------------------------------------------------------------------------------------
// 1. The meter on a state that is exactly hydrostatic

// The initial lattice carries the pressure p = rho0 g (h - y) (make_initial_state), so the meter,
// which carries each particle's pressure hydrostatically to the wall point, must give
// rho0 g (h - y) at every wet wall point whatever the kernel weights, but for one thing: it
// carries the pressure with the particle's own density rho_j (the SPH momentum equation's
// dp/dy = -rho g), which exceeds rho0 by the lattice's hydrostatic compression, over at most a
// kernel support h: asserted within max_j |rho_j/rho0 - 1| rho0 g h_kernel. The moments of this
// field about the centre of the bottom are
// +-rho g h^3/6 per side wall (integral of rho g (h - y) y dy), 0 for the bottom (symmetric);
// the profile is integrated by the midpoint rule over cells of dx/2, exact for the linear
// profile except in the cell that holds the wet/dry line, where the cut at the kernel sum 1/4
// sits within a kernel support h of y = h: the error is at most rho g h_kernel^2 / 2 times the
// lever h, i.e. a relative 3 (h_kernel/h)^2 of rho g h^3/6 (asserted).
TEST(WallPressureMeter, HydrostaticLatticeReadsTheHydrostaticField) {
  NumericsSpec n;
  n.particles_x = 60;
  const SimParams p = derive_params(TankSpec{}, FluidSpec{}, n);
  const SimState s = make_initial_state(p);
  const double h = p.tank.fill_height, rgh = kRho * kGravity * h;
  std::vector<PressureProbe> gauges = side_gauges({0.0, 0.02, 0.05, 0.08});
  gauges.push_back({"b0", Wall::kBottom, 0.0});
  gauges.push_back({"b2", Wall::kBottom, 0.2});
  gauges.push_back({"roof", Wall::kRoof, 0.2});
  WallPressureMeter meter(p, gauges);
  const Particles& f = s.particles;
  meter.measure(f.x.data(), f.y.data(), f.rho.data(), f.p.data(), 0.0, -kGravity);
  double compression = 0.0;
  for (double rho : f.rho) compression = std::max(compression, std::abs(rho / kRho - 1.0));
  const double tol = compression * kRho * kGravity * p.h + 1e-12 * rgh;
  for (std::size_t g = 0; g < gauges.size(); ++g) {
    const double y = gauges[g].wall == Wall::kBottom ? 0.0 : gauges[g].at;
    const double expected = gauges[g].wall == Wall::kRoof ? 0.0 : kRho * kGravity * (h - y);
    EXPECT_NEAR(meter.probe_pressure()[g], expected, tol) << gauges[g].name;
  }
  const double m_wall = kRho * kGravity * h * h * h / 6.0;
  const double tol_m = 3.0 * (p.h / h) * (p.h / h) * m_wall;
  const WallLoads& l = meter.loads();
  std::printf(
      "[ measured ] hydrostatic lattice: left %.5f, right %.5f N m/m (rho g h^3/6 = %.5f),"
      " bottom %.3g, ebp %.3g, ibp %.3g, roof %.3g\n",
      l.moment_left, l.moment_right, m_wall, l.moment_bottom, l.moment_ebp, l.moment_ibp,
      l.roof_force);
  EXPECT_NEAR(l.moment_left, m_wall, tol_m);
  EXPECT_NEAR(l.moment_right, -m_wall, tol_m);
  EXPECT_NEAR(l.moment_ebp, 0.0, 1e-9 * m_wall);
  EXPECT_NEAR(l.moment_ibp, 0.0, 1e-9 * m_wall);
  EXPECT_EQ(l.roof_force, 0.0);
  // the cost of a measurement beside a time step of the paper case, with the gauges above and
  // with none (run_sph() measures every force_window / (20 dt) steps: every 10th here)
  {
    SimState stepped = make_initial_state(p);
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < 200; ++k) step(p, stepped, 0.0);
    std::printf(
        "[ measured ] one AB4 step of the paper lattice: %.2f us\n",
        1e6 / 200 *
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  WallPressureMeter bare(p, {});
  for (WallPressureMeter* m : {&meter, &bare}) {
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < 2000; ++k)
      m->measure(f.x.data(), f.y.data(), f.rho.data(), f.p.data(), 0.0, -kGravity);
    const double us =
        1e6 / 2000 *
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ measured ] one measurement of the 900-particle lattice, %s gauges: %.2f us\n",
                m == &bare ? "no" : "11", us);
  }
}

// The profile of every wall is the meter's definition (wall_loads.hpp) summed directly: over
// every particle and its images across the two end walls, each with the branching kernel
// WendlandC2Kernel::w, on a scrambled liquid that wets all four walls (a nearly full tank, each
// particle moved by up to 0.4 dx and dy, densities within 2 % and pressures of either sign) under
// a tilted body force. The meter bins the images along each wall and sums only those of a
// cell's neighbouring bins, in another order: the two agree to round-off (1e-12 of the largest
// carried pressure, for sums of some thirty terms of 1e-16 each), and a cell where the
// denominator lies within 1e-9 of the wet threshold 1/4 is skipped (round-off may put it on
// either side). The same bits on every instruction set the machine runs.
TEST(WallPressureMeter, ProfileIsTheShepardSumOverEveryParticleAndImage) {
  TankSpec tank;
  tank.fill_height = 0.395;  // of 0.4: the roof is wet
  NumericsSpec n = fast_numerics();
  const SimParams p = derive_params(tank, FluidSpec{}, n);
  SimState s = make_initial_state(p);
  Particles& f = s.particles;
  std::uint64_t state = 12345;
  auto uniform = [&state] {  // in [-1, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) * 0x1.0p-52 - 1.0;
  };
  for (int j = 0; j < p.particles; ++j) {
    f.x[j] = std::clamp(f.x[j] + 0.4 * p.dx * uniform(), 1e-6, p.tank.length - 1e-6);
    f.y[j] = std::clamp(f.y[j] + 0.4 * p.dy * uniform(), 1e-6, p.tank.height - 1e-6);
    f.rho[j] *= 1.0 + 0.02 * uniform();
    f.p[j] = 2000.0 * uniform();
  }
  const double fx = 1.3, fy = -kGravity;
  const WendlandC2Kernel kernel(p.h);
  const double L = p.tank.length, H = p.tank.height;
  const Isa before = current_isa();
  std::vector<std::vector<double>> first(4);
  for (Isa isa : {Isa::kAvx512, Isa::kAvx2, Isa::kBaseline}) {
    if (!isa_supported(isa)) continue;
    set_isa(isa);
    WallPressureMeter meter(p, {});
    meter.measure(f.x.data(), f.y.data(), f.rho.data(), f.p.data(), fx, fy);
    int wet[4] = {0, 0, 0, 0}, dry = 0;
    for (int w = 0; w < 4; ++w) {
      const Wall wall = Wall(w);
      const std::vector<double>& profile = meter.profile(wall);
      if (first[w].empty()) first[w] = profile;
      EXPECT_EQ(profile, first[w]) << to_string(isa) << ": not the same bits, wall " << w;
      const double length = wall == Wall::kLeft || wall == Wall::kRight ? H : L;
      const double ds = meter.profile_step(wall);
      double largest = 0.0;
      for (std::size_t k = 0; k < profile.size(); ++k) {
        const double sk = (double(k) + 0.5) * ds;
        // the wall point and the particles' coordinates along and from the wall
        const double xw = wall == Wall::kLeft ? 0.0 : wall == Wall::kRight ? L : sk;
        const double yw = wall == Wall::kBottom ? 0.0 : wall == Wall::kRoof ? H : sk;
        double num = 0.0, den = 0.0;
        for (int j = 0; j < p.particles; ++j) {
          const bool side = wall == Wall::kLeft || wall == Wall::kRight;
          const double sj = side ? f.y[j] : f.x[j];
          const double dj = wall == Wall::kLeft     ? f.x[j]
                            : wall == Wall::kRight  ? L - f.x[j]
                            : wall == Wall::kBottom ? f.y[j]
                                                    : H - f.y[j];
          const double carried = f.p[j] + f.rho[j] * (fx * (xw - f.x[j]) + fy * (yw - f.y[j]));
          largest = std::max(largest, std::abs(carried));
          for (double si : {sj, -sj, 2.0 * length - sj}) {
            const double wj = p.mass / f.rho[j] * kernel.w(std::hypot(dj, sk - si));
            num += wj * carried;
            den += wj;
          }
        }
        if (std::abs(den - 0.25) < 1e-9) continue;
        const double expected = den >= 0.25 ? num / den : 0.0;
        EXPECT_NEAR(profile[k], expected, 1e-12 * largest) << "wall " << w << " cell " << k;
        (den >= 0.25 ? wet[w] : dry) += 1;
      }
    }
    // the comparison covers wet cells of every wall, the roof's included, and dry ones
    for (int w = 0; w < 4; ++w) EXPECT_GT(wet[w], 10) << to_string(isa) << " wall " << w;
    EXPECT_GT(dry, 0) << to_string(isa);
  }
  set_isa(before);
}

// ---------------------------------------------------------------------------------------------
// 2. Observation never changes the run, and the loads do not depend on the output interval

TEST(SphLoads, IndependentOfTheOutputInterval) {
  const SimParams p = derive_params(TankSpec{}, FluidSpec{}, fast_numerics(), 1.0);
  const Accelerogram rec = record_of(1.5, [](double t) { return 1.0 * std::sin(2 * kPi * t); });
  OutputSpec a, b;
  a.interval = 0.01;
  b.interval = 0.03;
  b.pressure_probes = side_gauges({0.02, 0.05});
  const RunResult ra = run_sph(p, rec, a), rb = run_sph(p, rec, b);
  ASSERT_EQ(ra.status, RunStatus::kSucceeded) << ra.reason;
  ASSERT_EQ(rb.status, RunStatus::kSucceeded) << rb.reason;
  // the same trajectory whatever is observed: the same base shear peak and the same loads
  EXPECT_EQ(ra.force_max_abs, rb.force_max_abs);
  EXPECT_EQ(ra.loads.moment_ebp_max_abs, rb.loads.moment_ebp_max_abs);
  EXPECT_EQ(ra.loads.moment_ibp_max_abs, rb.loads.moment_ibp_max_abs);
  EXPECT_EQ(ra.loads.moment_ibp_t_max, rb.loads.moment_ibp_t_max);
  // a sample at a time both share is the same
  ASSERT_GE(ra.time.size(), 31u);
  ASSERT_GE(rb.time.size(), 11u);
  EXPECT_DOUBLE_EQ(ra.time[30], rb.time[10]);
  EXPECT_EQ(ra.loads.moment_ebp[30], rb.loads.moment_ebp[10]);
  EXPECT_EQ(ra.force[30], rb.force[10]);
  EXPECT_GT(ra.loads.moment_ebp_max_abs, 0.0);
}

// ---------------------------------------------------------------------------------------------
// 3. A constant horizontal acceleration reached by a slow ramp

// a_g rises as (1 - cos)/2 from 0 to a = 0.1 g over 3 s (3.4 first-mode periods T1), then
// stays; the means over the next two periods T1 are compared with the tilted hydrostatic field
// of the tank frame's body force (-a, -g): the surface slope -a/g through (L/2, h),
//   p(x, y) = rho [g (h - y) - a (x - L/2)],  wall depths h_l,r = h +- a L / (2 g),
//   EBP = rho g (h_l^3 - h_r^3) / 6,  IBP = EBP + rho a L^3 / 12,  base shear = m a.
// What the comparison can miss by, from physics:
//  - the free first mode left by the ramp: a (1 - cos)/2 ramp over 3.4 T1 leaves at most
//    |cos(w1 T_r / 2)| / |(w1 T_r / pi)^2 - 1| = 1/45 of the static tilt (the ramp's spectrum at
//    w1), and the mean over two whole periods cancels it to first order;
//  - the surface, the base shear and the pressures are then known to the resolution of the
//    lattice: a gauge reads the surface within dx/2 (SphRest: the settled Wendland lattice is
//    level within dx/2), and a level error of dx/2 moves the hydrostatic pressure by
//    rho g dx/2 and a wall's moment by rho g h_w^2 dx/4;
//  - the base shear is the mass times a exactly in equilibrium (momentum balance of the
//    liquid in the tank frame); the residual mode's mean over two periods is zero, so the
//    1/45 residual bounds the error: asserted within 1/45 of m a.
// The slope from two gauges 0.3 m apart is known within (dx/2 + dx/2) / 0.3.
TEST(SphLoads, ConstantHorizontalAccelerationGivesTheTiltedHydrostaticField) {
  const double a = 0.1 * kGravity, ramp = 3.0;
  const double t1 = 2.0 * kPi / sloshing_omega(0.4, 0.1, 1), duration = ramp + 2.0 * t1;
  const SimParams p = derive_params(TankSpec{}, FluidSpec{}, fast_numerics(60), a);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"x05", 0.05}, {"x35", 0.35}};
  const std::vector<double> heights = {0.02, 0.05, 0.08};
  out.pressure_probes = side_gauges(heights);
  const RunResult r = run_sph(p, ramp_record(a, ramp, duration), out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  const double L = p.tank.length, h = p.tank.fill_height, dx = p.dx;
  auto mean = [&](const std::vector<double>& v) { return mean_over(r.time, v, ramp, duration); };

  const double slope = (mean(r.probes[0].elevation) - mean(r.probes[1].elevation)) / 0.3;
  const double mass = r.diagnostics.mass_initial, force = mean(r.force);
  std::printf(
      "[ measured ] constant a = 0.1 g, %d across: surface slope %.4f (a/g = 0.1, "
      "tolerance %.4f), base shear %.3f N/m (m a = %.3f, tolerance %.3f)\n",
      p.nx, slope, dx / 0.3, force, mass * a, mass * a / 45.0);
  EXPECT_NEAR(slope, a / kGravity, dx / 0.3);
  EXPECT_NEAR(force, mass * a, mass * a / 45.0);

  const double tol_p = kRho * kGravity * 0.5 * dx;
  for (std::size_t g = 0; g < out.pressure_probes.size(); ++g) {
    const PressureProbe& probe = out.pressure_probes[g];
    const double x = probe.wall == Wall::kLeft ? 0.0 : L;
    const double expected = kRho * (kGravity * (h - probe.at) - a * (x - 0.5 * L));
    const double measured = mean(r.pressure_probes[g].pressure);
    std::printf("[ measured ]   %s: %.1f Pa (tilted field %.1f, tolerance %.1f)\n",
                probe.name.c_str(), measured, expected, tol_p);
    EXPECT_NEAR(measured, expected, tol_p) << probe.name;
  }
  const double hl = h + a * L / (2.0 * kGravity), hr = h - a * L / (2.0 * kGravity);
  const double ebp = kRho * kGravity * (hl * hl * hl - hr * hr * hr) / 6.0;
  const double ibp = ebp + kRho * a * L * L * L / 12.0;
  const double tol_m = kRho * kGravity * (hl * hl + hr * hr) * dx / 4.0;
  const double m_ebp = mean(r.loads.moment_ebp), m_ibp = mean(r.loads.moment_ibp);
  std::printf(
      "[ measured ]   EBP %.4f N m/m (tilted field %.4f), IBP %.4f (%.4f), "
      "tolerance %.4f\n",
      m_ebp, ebp, m_ibp, ibp, tol_m);
  EXPECT_NEAR(m_ebp, ebp, tol_m);
  EXPECT_NEAR(m_ibp, ibp, tol_m);
  EXPECT_GT(m_ebp, 0.0);  // the sign convention: a tank accelerating toward +x, positive
}

// ---------------------------------------------------------------------------------------------
// 4. A constant vertical acceleration

// The liquid rests 0.3 s, then a_v rises as (1 - cos)/2 from 0 to 0.5 g over 1 s and stays for
// 0.5 s; the liquid feels g + a_v, so its hydrostatic pressure rho (g + a_v)(h - y) is
// (1 + a_v/g) times that at rest (THEORY.md 3.4), and a flat surface stays flat: no sloshing,
// no base shear, no moment. Each gauge's mean over the last 0.4 s is compared with (1 + a_v/g)
// times its own mean at rest (0.1-0.3 s), which takes out what the gauge reads at rest beside
// rho g (h - y) (the bottom gauge of the settled Wendland lattice reads about 5 % high, the
// pressure of the layer next to the mirrored ghosts); what is left is the level: the surface
// is level within dx/2 (SphRest), so the ratio is known within (dx/2) / (h - y) of the gauge's
// depth. The moments within the same level error's moment (1 + a_v/g) rho g h^2 dx/2
// (ConstantHorizontal... above), the base shear within its force on a wall, (1 + a_v/g)
// rho g h dx/2. The ramp's time scale (1 s) is 100 times the acoustic period, so the
// compression follows it quasi-statically.
TEST(SphLoads, ConstantVerticalAccelerationScalesThePressures) {
  const double av = 0.5 * kGravity, rest = 0.3, ramp = 1.0, duration = 1.8;
  const Accelerogram horizontal = record_of(duration, [](double) { return 0.0; });
  const Accelerogram vertical = record_of(duration, [=](double t) {
    return t < rest ? 0.0 : t < rest + ramp ? 0.5 * av * (1.0 - std::cos(kPi * (t - rest) / ramp)) : av;
  });
  // the time step for the largest body force, g + a_v (derive_params takes the horizontal peak
  // whose hypot with g gives it)
  const double peak = std::sqrt((kGravity + av) * (kGravity + av) - kGravity * kGravity);
  const SimParams p = derive_params(TankSpec{}, FluidSpec{}, fast_numerics(60), peak);
  OutputSpec out;
  out.interval = 0.01;
  const std::vector<double> heights = {0.02, 0.05, 0.08};
  out.pressure_probes = side_gauges(heights);
  out.pressure_probes.push_back({"bottom_mid", Wall::kBottom, 0.2});
  const RunResult r = run_sph(p, GroundMotion(horizontal, &vertical), out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  const double h = p.tank.fill_height, dx = p.dx, scale = 1.0 + av / kGravity;
  auto shaken = [&](const std::vector<double>& v) { return mean_over(r.time, v, 1.4, duration); };
  for (std::size_t g = 0; g < out.pressure_probes.size(); ++g) {
    const PressureProbe& probe = out.pressure_probes[g];
    const double y = probe.wall == Wall::kBottom ? 0.0 : probe.at;
    const double at_rest = mean_over(r.time, r.pressure_probes[g].pressure, 0.1, rest);
    const double ratio = shaken(r.pressure_probes[g].pressure) / at_rest;
    const double tol = scale * 0.5 * dx / (h - y);
    std::printf("[ measured ] constant a_v = 0.5 g: %s %.1f Pa at rest (rho g (h - y) = %.1f), "
                "ratio %.4f (1 + a_v/g = %.2f, tolerance %.4f)\n",
                probe.name.c_str(), at_rest, kRho * kGravity * (h - y), ratio, scale, tol);
    EXPECT_NEAR(ratio, scale, tol) << probe.name;
  }
  const double tol_m = scale * kRho * kGravity * h * h * 0.5 * dx;
  const double tol_f = scale * kRho * kGravity * h * 0.5 * dx;
  std::printf("[ measured ]   EBP %.2e, IBP %.2e N m/m (tolerance %.3f), base shear %.2e N/m "
              "(tolerance %.2f)\n",
              shaken(r.loads.moment_ebp), shaken(r.loads.moment_ibp), tol_m, shaken(r.force), tol_f);
  EXPECT_NEAR(shaken(r.loads.moment_ebp), 0.0, tol_m);
  EXPECT_NEAR(shaken(r.loads.moment_ibp), 0.0, tol_m);
  EXPECT_NEAR(shaken(r.force), 0.0, tol_f);
}

// The linear model adds the rigid rho a_v (h - y) to its gauge pressures and nothing to its
// moments or elevations (THEORY.md 3.4), and says it ignores parametric sloshing.
TEST(LinearLoads, VerticalShakingAddsTheRigidPressureOnly) {
  const TankSpec tank;
  const Accelerogram h = record_of(3.0, [](double t) { return 0.3 * std::sin(2 * kPi * t); });
  const Accelerogram v = record_of(3.0, [](double t) { return 2.0 * std::sin(2 * kPi * 3.0 * t); });
  OutputSpec out;
  out.interval = 0.05;
  out.pressure_probes = {{"l", Wall::kLeft, 0.03}, {"b", Wall::kBottom, 0.1}};
  const RunResult plain = run_linear(tank, FluidSpec{}, LinearSpec{}, h, out);
  const RunResult both = run_linear(tank, FluidSpec{}, LinearSpec{}, GroundMotion(h, &v), out);
  ASSERT_EQ(plain.time.size(), both.time.size());
  for (std::size_t j = 0; j < plain.time.size(); ++j) {
    const double av = v.at(plain.time[j]);
    EXPECT_NEAR(both.pressure_probes[0].pressure[j] - plain.pressure_probes[0].pressure[j],
                kRho * av * (tank.fill_height - 0.03), 1e-9);
    EXPECT_NEAR(both.pressure_probes[1].pressure[j] - plain.pressure_probes[1].pressure[j],
                kRho * av * tank.fill_height, 1e-9);
    EXPECT_EQ(both.loads.moment_ibp[j], plain.loads.moment_ibp[j]);
    EXPECT_EQ(both.force[j], plain.force[j]);
  }
  EXPECT_NE(both.loads.filter.find("parametric"), std::string::npos) << both.loads.filter;
  EXPECT_EQ(plain.loads.filter.find("parametric"), std::string::npos) << plain.loads.filter;
}

// ---------------------------------------------------------------------------------------------
// 5. The linear model's loads: its moments are the integrals of its own wall pressures

// The linear model gives the moments in closed form (modal sums, docs/loads.md) and the gauge
// pressures from the potential; integrating the gauge pressures numerically over the walls
// (Simpson, 81 points a wall) must give the same moments and the base shear within Simpson's
// error, below 1e-6 of the peak for these smooth (cosh) profiles; the static limit of a
// constant a (after the record's end the modes have settled under damping 0.5) must be the
// tilted field's rho a L h^2/2 and rho a L^3/12 exactly in linear theory.
TEST(LinearLoads, MomentsAreTheIntegralsOfTheWallPressures) {
  const TankSpec tank;
  const double L = tank.length, h = tank.fill_height;
  const Accelerogram rec =
      record_of(4.0, [](double t) { return 0.5 * std::sin(2 * kPi * 0.9 * t); });
  OutputSpec out;
  out.interval = 0.05;
  const int n = 80;  // Simpson intervals
  for (int k = 0; k <= n; ++k) {
    out.pressure_probes.push_back({"l", Wall::kLeft, h * k / n});
    out.pressure_probes.push_back({"r", Wall::kRight, h * k / n});
    out.pressure_probes.push_back({"b", Wall::kBottom, L * k / n});
  }
  LinearSpec lin;
  lin.modes = 200;
  const RunResult r = run_linear(tank, FluidSpec{}, lin, rec, out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded);
  double worst_ebp = 0.0, worst_ibp = 0.0, worst_force = 0.0;
  for (std::size_t j = 0; j < r.time.size(); ++j) {
    double ebp = 0.0, bottom = 0.0, force = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      const double y = h * k / n, x = L * k / n;
      const double pl = r.pressure_probes[3 * k].pressure[j];
      const double pr = r.pressure_probes[3 * k + 1].pressure[j];
      const double pb = r.pressure_probes[3 * k + 2].pressure[j];
      ebp += w * (pl - pr) * y * h / (3.0 * n);
      force += w * (pl - pr) * h / (3.0 * n);
      bottom += -w * pb * (x - 0.5 * L) * L / (3.0 * n);
    }
    worst_ebp = std::max(worst_ebp, std::abs(ebp - r.loads.moment_ebp[j]));
    worst_ibp = std::max(worst_ibp, std::abs(ebp + bottom - r.loads.moment_ibp[j]));
    worst_force = std::max(worst_force, std::abs(force - r.force[j]));
  }
  std::printf(
      "[ measured ] linear loads against the integrals of its pressures: EBP %.2e, IBP "
      "%.2e N m/m (peaks %.3f, %.3f), force %.2e N/m (peak %.3f)\n",
      worst_ebp, worst_ibp, r.loads.moment_ebp_max_abs, r.loads.moment_ibp_max_abs, worst_force,
      r.force_max_abs);
  EXPECT_LT(worst_ebp, 1e-6 * r.loads.moment_ebp_max_abs);
  EXPECT_LT(worst_ibp, 1e-6 * r.loads.moment_ibp_max_abs);
  EXPECT_LT(worst_force, 1e-6 * r.force_max_abs);
  EXPECT_GT(r.loads.moment_ebp_max_abs, 0.0);
  EXPECT_EQ(r.loads.roof_force_max, 0.0);

  // the static limit: a constant a, heavily damped modes
  const double a = 0.5;
  const Accelerogram still = record_of(20.0, [=](double) { return a; });
  LinearSpec damped;
  damped.damping_ratio = 0.5;
  OutputSpec one;
  one.interval = 0.5;
  one.pressure_probes = {{"l", Wall::kLeft, 0.05}, {"r", Wall::kRight, 0.05}};
  const RunResult s = run_linear(tank, FluidSpec{}, damped, still, one);
  const double rho = kRho;
  EXPECT_NEAR(s.loads.moment_ebp.back(), rho * a * L * h * h / 2.0, 1e-6);
  EXPECT_NEAR(s.loads.moment_ibp.back(), rho * a * L * h * h / 2.0 + rho * a * L * L * L / 12.0,
              1e-6);
  EXPECT_NEAR(s.pressure_probes[0].pressure.back(), rho * (kGravity * 0.05 + a * L / 2.0), 1e-6);
  EXPECT_NEAR(s.pressure_probes[1].pressure.back(), rho * (kGravity * 0.05 - a * L / 2.0), 1e-6);
}

// ---------------------------------------------------------------------------------------------
// 6. Small harmonic forcing: wall pressure against linear potential theory

// The off-resonance case of SphHarmonic (test_sph.cpp: a_g = A sin(2 pi f t), f = 0.7 f1,
// A = 0.25 m/s^2, a sin^2 ramp over two periods, 7 s; linear: 9.4 mm at the wall, k1 eta = 0.07)
// with the numerics of the fast preset; the component at f of the left wall's pressure at
// three heights, over the last four periods, against linear potential theory (run_linear on
// the same record, damping 1 %). Tolerance on the amplitude ratio, from physics:
//  - 5 %, the fast preset's accuracy on the forced response (SphHarmonic.FastPreset...,
//    docs/accuracy.md), which the convective part of the pressure inherits;
//  - the gauge averages over a half-support next to the wall: at the wall the relative
//    velocity's normal component vanishes, so the pressure gradient there is rho f, which the
//    hydrostatic carry removes exactly; what remains is the curvature of the dynamic pressure,
//    at most (k1 h_kernel)^2 / 2 of it (the cosh/cos modal shape over a distance h_kernel);
// the phase within 0.1 rad, as for the elevation in SphHarmonic.FastPreset...
TEST(SphLoads, HarmonicWallPressureMatchesLinearTheory) {
  const double f1 = sloshing_omega(0.4, 0.1, 1) / (2.0 * kPi);
  const double f = 0.7 * f1, period = 1.0 / f, amp = 0.25, duration = 7.0;
  const Accelerogram rec = record_of(duration, [&](double t) {
    const double ramp = t < 2.0 * period ? std::pow(std::sin(0.25 * kPi * t / period), 2) : 1.0;
    return amp * ramp * std::sin(2 * kPi * f * t);
  });
  const SimParams p = derive_params(TankSpec{}, FluidSpec{}, fast_numerics(), amp);
  OutputSpec out;
  out.interval = 0.005;
  const std::vector<double> heights = {0.02, 0.05, 0.08};
  for (double y : heights) out.pressure_probes.push_back({"left", Wall::kLeft, y});
  const RunResult sph = run_sph(p, rec, out);
  ASSERT_EQ(sph.status, RunStatus::kSucceeded) << sph.reason;
  LinearSpec lin;
  lin.damping_ratio = 0.01;
  const RunResult linear = run_linear(p.tank, p.fluid, lin, rec, out);
  const double t0 = duration - 4.0 * period, k1 = kPi / p.tank.length;
  const double tol = 0.05 + 0.5 * (k1 * p.h) * (k1 * p.h);
  for (std::size_t g = 0; g < heights.size(); ++g) {
    const Harmonic hs = fit_harmonic(sph.time, sph.pressure_probes[g].pressure, f, t0, duration);
    const Harmonic hl =
        fit_harmonic(linear.time, linear.pressure_probes[g].pressure, f, t0, duration);
    const double dphase = std::remainder(hs.phase - hl.phase, 2.0 * kPi);
    std::printf(
        "[ measured ] harmonic wall pressure at y = %.2f m: SPH %.2f Pa, linear %.2f Pa "
        "(ratio %.4f, tolerance %.3f), phase %+.3f rad\n",
        heights[g], hs.amplitude, hl.amplitude, hs.amplitude / hl.amplitude, tol, dphase);
    EXPECT_NEAR(hs.amplitude / hl.amplitude, 1.0, tol) << heights[g];
    EXPECT_LT(std::abs(dphase), 0.1) << heights[g];
  }
  // the moments too, with the same tolerance (they integrate the same pressures)
  const Harmonic ms = fit_harmonic(sph.time, sph.loads.moment_ebp, f, t0, duration);
  const Harmonic ml = fit_harmonic(linear.time, linear.loads.moment_ebp, f, t0, duration);
  const Harmonic is = fit_harmonic(sph.time, sph.loads.moment_ibp, f, t0, duration);
  const Harmonic il = fit_harmonic(linear.time, linear.loads.moment_ibp, f, t0, duration);
  std::printf(
      "[ measured ] harmonic EBP: SPH %.4f, linear %.4f N m/m (ratio %.4f); IBP: SPH "
      "%.4f, linear %.4f (ratio %.4f)\n",
      ms.amplitude, ml.amplitude, ms.amplitude / ml.amplitude, is.amplitude, il.amplitude,
      is.amplitude / il.amplitude);
  EXPECT_NEAR(ms.amplitude / ml.amplitude, 1.0, tol);
  EXPECT_NEAR(is.amplitude / il.amplitude, 1.0, tol);
}

}  // namespace
}  // namespace slosh::core
