// Physics invariants of the SPH engine (sph.hpp, run.hpp): a tank at rest stays at rest, mass is
// conserved, a mirror-symmetric state stays symmetric, pair forces cancel, and the sloshing
// frequency and harmonic response match linear theory (THEORY.md section 1) within tolerances
// stated and justified next to each test. Measured figures are printed as "[ measured ]" lines.
#include <gtest/gtest.h>

#include <ostream>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "records.hpp"
#include "slosh/core/accelerogram.hpp"
#include "slosh/core/free_surface.hpp"
#include "slosh/core/linear_model.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/run.hpp"
#include "slosh/core/series.hpp"
#include "slosh/core/sph.hpp"

#include "jittered_state.hpp"

namespace slosh::core {
namespace {

constexpr double kPi = std::numbers::pi;

// Paper numerics with particles_x across the length and the time step scaled with dx from the
// paper's 5e-5 s at 60 across.
NumericsSpec numerics_at(int particles_x, KernelType kernel = KernelType::kSpiky,
                         double settle_time = 0.0) {
  NumericsSpec n;
  n.kernel = kernel;
  n.particles_x = particles_x;
  n.dt = 5e-5 * 60.0 / particles_x;
  n.settle_time = settle_time;
  return n;
}

SimParams params_for(const NumericsSpec& numerics, const TankSpec& tank = TankSpec{}) {
  return derive_params(tank, FluidSpec{}, numerics);
}

// A record of zeros: the tank at rest for `duration` seconds.
Accelerogram rest_record(double duration) {
  return Accelerogram::uniform(duration, {0.0, 0.0}, 0.0, "rest");
}

using test::record_of;

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double f1_paper() { return sloshing_omega(0.4, 0.1, 1) / (2.0 * kPi); }

double wrap_angle(double a) { return std::remainder(a, 2.0 * kPi); }

// ---------------------------------------------------------------------------------------------
// 1. A tank at rest stays at rest

// What the lattice does at rest, and so what its verdict must say (below).
enum class Rest {
  kQuiet,   // stays below the lattice-noise floor: lattice_noise passes
  kErupts,  // linearly unstable: it moves of itself, and lattice_noise says so
  kEither,  // not robust: either, decided by round-off; the verdict must match what it did
};
struct RestCase {
  const char* name;
  KernelType kernel;
  double settle_time;        // s
  Rest rest;
  double density_deviation;  // bound on max |rho/rho0 - 1|
  double surface_bound;      // bound on |eta| of gauges and outline, in particle spacings dx
};
// Test names in ctest read the case name, not its bytes.
void PrintTo(const RestCase& c, std::ostream* os) { *os << c.name; }

class SphRest : public ::testing::TestWithParam<RestCase> {};

// Zero excitation for 2 s at the paper resolution (60 x 15): no particle leaves, the density
// stays within 1% of rho0 (the hydrostatic start is at most 0.5% above it; 1.5% is asserted for
// the paper preset, whose stirring takes it to 0.0099), the free surface from five gauges at
// every output time and from the outline at the end is flat within dx/2 (a particle's own
// half-spacing; dx for the paper preset, see below), no energy is created (the energy balance of
// docs/quality.md: with no forcing, whatever moves took its energy from the lattice's own
// potential and elastic energy, so kinetic + potential + elastic never rises; the speeds this
// allows are bounded by the lattice's own energy, so no bound on speed is set by hand), and the
// verdict's lattice_noise check tells what the lattice did. Its floor is a tenth of a particle
// spacing per first-mode period (0.75 mm/s here: such a speed moves nothing by a spacing within
// the record's first cycles), and with no forcing the check compares the largest rms particle
// speed with it:
//   - the settled Wendland lattice stays below it (its largest particle speed too), and the
//     check passes;
//   - the paper preset's lattice is linearly unstable (below): it must move of itself, and the
//     check must fail, making the verdict "suspect";
//   - the settled spiky lattice does either, by round-off (below); the check must agree with
//     the rms speed of the final snapshot's velocities, which it bounds from above (it is the
//     largest over the run), and flag it whenever that speed is above the floor.
//
// The paper preset is not at rest: the square lattice of the spiky kernel under positive
// pressure is linearly unstable to a zigzag shear of alternate rows (about 43/s at the bottom
// pressure, beta = 2); it erupts at t ~ 0.65 s and the speed reaches about 0.13 m/s (13% of
// sqrt(g h_l)), a particle-scale stirring that leaves the surface flat to within a particle
// spacing: particles at the surface are displaced by up to their spacing. The test asserts no
// energy created, not rest, and a surface within dx. When it erupts, and how the surface
// looks then, depends on round-off: over the unperturbed lattice and five ensemble members
// (perturbations of 1e-6 dx, RunControl::perturbation_seed 1-5) the gauges read 2.1-2.5 mm and
// the outline 2.5-4.3 mm with the former pair loop (half list, scatter), 2.2-2.6 and 2.5-5.7 mm
// with the gather-only one (dx = 6.7 mm), so dx/2 would test round-off. The same holds for the
// settled spiky lattice (outline 1.3-3.3 mm in both builds). Measured maximum speeds over the 2 s (output
// every 0.01 s):
//   paper (spiky, no settling)           0.13-0.14 m/s, density deviation 0.0094-0.0099
//   spiky, settle 3 s (tau 0.1 s)        1.9e-4 m/s at 60 across with one summation order,
//                                        0.0215 m/s with another (round-off only); 5e-4 at
//                                        30, 1.4e-3 at 90, 0.036-0.05 at 120 across: settling
//                                        the spiky lattice is not robust (it relaxes to a
//                                        glassy state that can yield again), so its
//                                        speed is bounded by the energy balance and its
//                                        verdict, as above
//   Wendland C2, settle 0.5 s            2.3e-4 m/s (9e-5 at 120 across; 2.8e-3 without
//                                        settling, the breathing of the initial lattice)
TEST_P(SphRest, TankAtRestStaysAtRest) {
  const RestCase& c = GetParam();
  const SimParams p = params_for(numerics_at(60, c.kernel, c.settle_time));
  const double duration = 2.0;
  OutputSpec out;
  out.interval = 0.01;
  for (double x : {0.5 * p.dx, 0.1, 0.2, 0.3, 0.4 - 0.5 * p.dx}) out.probes.push_back({"g", x});
  out.snapshot_times = {duration};
  const RunResult r = run_sph(p, rest_record(duration), out);

  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  EXPECT_EQ(r.diagnostics.mass_final, r.diagnostics.mass_initial);
  EXPECT_LT(r.diagnostics.max_density_deviation, c.density_deviation);
  double eta_max = 0.0;
  for (const ProbeSeries& s : r.probes) eta_max = std::max(eta_max, max_abs(s.elevation));
  EXPECT_LT(eta_max, c.surface_bound * p.dx);
  ASSERT_EQ(r.snapshots.size(), 1u);
  ASSERT_EQ(r.snapshots[0].surface.size(), static_cast<std::size_t>(p.nx + 1));
  double outline_max = 0.0;
  for (const Vec2& q : r.snapshots[0].surface)
    outline_max = std::max(outline_max, std::abs(q.y - p.tank.fill_height));
  EXPECT_LT(outline_max, c.surface_bound * p.dx);

  // the lattice-noise floor of the verdict (slosh/core/quality.cpp): 0.1 dy per first-mode period
  const double limit = 0.1 * p.dy * f1_paper();
  ASSERT_TRUE(r.quality);
  const QualityCheck* noise = nullptr;
  bool all_ok = true;
  for (const QualityCheck& q : r.quality->checks) {
    if (q.name == "energy_balance") {
      EXPECT_TRUE(q.ok) << c.name << ": energy created " << q.value;
    }
    if (q.name == "lattice_noise") noise = &q;
    all_ok = all_ok && q.ok;
  }
  ASSERT_NE(noise, nullptr);
  EXPECT_EQ(r.quality->verdict, all_ok ? "ok" : "suspect");
  // the rms speed of the final state, from the snapshot's velocities (the tank is at rest)
  double v2 = 0.0;
  for (const Vec2& u : r.snapshots[0].velocity) v2 += u.x * u.x + u.y * u.y;
  const double v_rms = std::sqrt(v2 / double(r.snapshots[0].velocity.size()));
  std::printf(
      "[ measured ] %s: max speed %.3g m/s, final rms speed %.3g m/s (floor %.3g), "
      "lattice_noise %.3g, density deviation %.4f, gauges %.2g m, outline %.2g m (bound %.2g m)\n",
      c.name, r.diagnostics.max_speed, v_rms, limit, noise->value,
      r.diagnostics.max_density_deviation, eta_max, outline_max, c.surface_bound * p.dx);
  // the check's value is the largest rms speed over the floor, so at least the final one's
  EXPECT_GE(noise->value, (1.0 - 1e-9) * v_rms / limit);
  switch (c.rest) {
    case Rest::kQuiet:
      EXPECT_LT(r.diagnostics.max_speed, limit);
      EXPECT_TRUE(noise->ok);
      break;
    case Rest::kErupts:
      EXPECT_FALSE(noise->ok);
      EXPECT_EQ(r.quality->verdict, "suspect");
      break;
    case Rest::kEither:
      if (v_rms > limit) {
        EXPECT_FALSE(noise->ok);
      }
      break;
  }
}

INSTANTIATE_TEST_SUITE_P(
    SphVariants, SphRest,
    ::testing::Values(RestCase{"paper", KernelType::kSpiky, 0.0, Rest::kErupts, 0.015, 1.0},
                      RestCase{"spiky_settled", KernelType::kSpiky, 3.0, Rest::kEither, 0.01, 1.0},
                      RestCase{"wendland_settled", KernelType::kWendlandC2, 0.5, Rest::kQuiet, 0.01,
                               0.5}),
    [](const ::testing::TestParamInfo<RestCase>& info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------------
// 2. Mass conservation

// Resonant shaking (1.5 m/s^2 at f1 for 1.5 s, coarse 30-across lattice) makes a wave of about
// 14 cm at the left wall with bounce-back (measured: 139 mm, 250 reflections); every particle
// stays inside, so the mass (particle count times m) is conserved exactly.
TEST(SphMass, ConservedExactlyInAShakenRun) {
  const SimParams p = params_for(numerics_at(30));
  const double f1 = f1_paper();
  const Accelerogram rec =
      record_of(1.5, [&](double t) { return 1.5 * std::sin(2 * kPi * f1 * t); });
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.5 * p.dx}};
  out.snapshot_times = {1.5};
  const RunResult r = run_sph(p, rec, out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  // the shaking is not trivial
  EXPECT_GT(r.probes[0].peak.max, 0.05);
  EXPECT_GT(r.diagnostics.bounce_events, 0);
  EXPECT_EQ(r.diagnostics.mass_final, r.diagnostics.mass_initial);
  EXPECT_DOUBLE_EQ(r.diagnostics.mass_initial,
                   p.fluid.density * p.tank.length * p.tank.fill_height);
  ASSERT_EQ(r.snapshots.size(), 1u);
  ASSERT_EQ(r.snapshots[0].position.size(), static_cast<std::size_t>(p.particles));
  for (const Vec2& q : r.snapshots[0].position) {
    EXPECT_TRUE(q.x >= 0.0 && q.x <= p.tank.length && q.y >= 0.0 && q.y <= p.tank.height);
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Mirror symmetry

class SphSymmetry : public ::testing::TestWithParam<KernelType> {};

// From the mirror-symmetric lattice with a velocity perturbation antisymmetric in x
// (u(x) = -u(L - x), v(x) = v(L - x); up to 2 cm/s), 0.3 s at rest keep the state mirror-
// symmetric: x_i + x_mirror(i) = L, y_i = y_mirror(i). The pair sums run in a different order
// for a particle and its mirror, so the two differ by round-off that the lattice instability
// amplifies (about 43/s for the spiky kernel). Measured asymmetry of positions after 0.3 s:
// 2e-11 m with the spiky kernel, 7e-15 m with Wendland C2. The tolerance 1e-10 m (1.5e-8 dx) is
// round-off order; a one-sided wall error (a right-wall ghost that keeps u instead of reversing
// it) fails it.
TEST_P(SphSymmetry, MirrorSymmetricStateStaysSymmetric) {
  const SimParams p = params_for(numerics_at(60, GetParam()));
  SimState s = make_initial_state(p);
  Particles& f = s.particles;
  const double L = p.tank.length;
  for (int j = 0; j < p.ny; ++j) {
    for (int i = 0; i < p.nx; ++i) {
      const int k = j * p.nx + i;
      const double x = f.x[k], y = f.y[k];
      f.u[k] = 0.02 * std::sin(2 * kPi * x / L) * (y / p.tank.fill_height);
      f.v[k] = 0.01 * std::cos(2 * kPi * x / L) * std::sin(kPi * y / p.tank.fill_height);
    }
  }
  const int steps = static_cast<int>(std::lround(0.3 / p.dt));
  for (int n = 0; n < steps; ++n) {
    const StepStatus st = step(p, s, 0.0);
    ASSERT_TRUE(st.ok) << st.reason;
  }
  double dx_sym = 0.0, dy_sym = 0.0, du_sym = 0.0, moved = 0.0;
  const std::vector<int> slot = slots_by_id(f);  // the particles by their lattice index
  for (int j = 0; j < p.ny; ++j) {
    for (int i = 0; i < p.nx; ++i) {
      const int k = slot[j * p.nx + i], m = slot[j * p.nx + (p.nx - 1 - i)];
      dx_sym = std::max(dx_sym, std::abs(f.x[k] + f.x[m] - L));
      dy_sym = std::max(dy_sym, std::abs(f.y[k] - f.y[m]));
      du_sym = std::max(du_sym, std::abs(f.u[k] + f.u[m]) + std::abs(f.v[k] - f.v[m]));
      moved = std::max(moved, std::abs(f.x[k] - (i + 0.5) * p.dx));
    }
  }
  std::printf(
      "[ measured ] %s: asymmetry x %.2g m, y %.2g m, velocity %.2g m/s; largest "
      "displacement %.2g m\n",
      to_string(GetParam()), dx_sym, dy_sym, du_sym, moved);
  EXPECT_GT(moved, 0.05 * p.dx);  // the perturbation really moved the particles
  EXPECT_LT(dx_sym, 1e-10);
  EXPECT_LT(dy_sym, 1e-10);
  EXPECT_LT(du_sym, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(SphKernels, SphSymmetry,
                         ::testing::Values(KernelType::kSpiky, KernelType::kWendlandC2),
                         [](const ::testing::TestParamInfo<KernelType>& info) {
                           return std::string(to_string(info.param));
                         });

// ---------------------------------------------------------------------------------------------
// 4. Pair forces cancel

struct ForceCase {
  KernelType kernel;
  double artificial_viscosity;
  double density_diffusion;
};
void PrintTo(const ForceCase& c, std::ostream* os) {
  *os << to_string(c.kernel) << " alpha " << c.artificial_viscosity << " delta " << c.density_diffusion;
}

class SphPairForces : public ::testing::TestWithParam<ForceCase> {};

// Internal pair forces (pressure, viscosity, artificial viscosity) are antisymmetric, so the
// total force on the fluid is the body force plus the ghosts' (walls') force: sum over fluid of
// m (du + a_g) equals state.wall_force in x, and, for a blob away from every wall (no ghosts),
// the total internal force vanishes in x and y. Tolerance: 1e-12 of the sum of |m du| (round-
// off); a reaction short by 1e-9 of the action fails it.
TEST_P(SphPairForces, InternalForcesCancel) {
  const ForceCase& c = GetParam();
  NumericsSpec n = numerics_at(40, c.kernel);
  n.artificial_viscosity = c.artificial_viscosity;
  n.density_diffusion = c.density_diffusion;
  const double a_g = 0.7;

  // with walls
  {
    const SimParams p = params_for(n);
    SimState s = jittered_state(p, 12345u);
    refresh_neighbours(p, s);
    ParticleRates rates;
    compute_rates(p, s, a_g, rates);
    ASSERT_GT(s.ghosts.count, 0);
    const std::vector<double>& du = rates.du;
    double sum = 0.0, scale = 0.0;
    for (int k = 0; k < p.particles; ++k) {
      sum += p.mass * (du[k] + a_g);
      scale += p.mass * std::abs(du[k] + a_g);
    }
    EXPECT_GT(std::abs(s.diagnostics.wall_force), 1e-6 * scale);  // the walls do push
    EXPECT_NEAR(sum, s.diagnostics.wall_force, 1e-12 * scale);
  }
  // a blob in the middle of a large tank: no ghosts at all
  {
    TankSpec tank;
    tank.length = 1.0;
    tank.height = 1.0;
    tank.fill_height = 0.1;
    n.particles_x = 100;  // dx = 0.01 m
    const SimParams p = params_for(n, tank);
    SimState s = jittered_state(p, 777u);
    for (int k = 0; k < p.particles; ++k) {
      // squeeze into x in [0.3, 0.7], lift to y in [0.4, 0.5]
      s.particles.x[k] = 0.3 + 0.4 * s.particles.x[k];
      s.particles.y[k] += 0.4;
    }
    refresh_neighbours(p, s);
    ParticleRates rates;
    compute_rates(p, s, a_g, rates);
    ASSERT_EQ(s.ghosts.count, 0);
    const std::vector<double>& du = rates.du;
    const std::vector<double>& dv = rates.dv;
    double fx = 0.0, fy = 0.0, scale = 0.0;
    for (int k = 0; k < p.particles; ++k) {
      fx += p.mass * (du[k] + a_g);
      fy += p.mass * (dv[k] + kGravity);
      scale += p.mass * (std::abs(du[k] + a_g) + std::abs(dv[k] + kGravity));
    }
    EXPECT_GT(scale, 1.0);  // the forces are not trivially zero
    EXPECT_EQ(s.diagnostics.wall_force, 0.0);
    EXPECT_NEAR(fx, 0.0, 1e-12 * scale);
    EXPECT_NEAR(fy, 0.0, 1e-12 * scale);
  }
}

INSTANTIATE_TEST_SUITE_P(SphOptions, SphPairForces,
                         ::testing::Values(ForceCase{KernelType::kSpiky, 0.0, 0.0},
                                           ForceCase{KernelType::kSpiky, 0.1, 0.1},
                                           ForceCase{KernelType::kWendlandC2, 0.0, 0.0},
                                           ForceCase{KernelType::kWendlandC2, 0.1, 0.1}),
                         [](const ::testing::TestParamInfo<ForceCase>& info) {
                           return std::string(to_string(info.param.kernel)) +
                                  (info.param.artificial_viscosity > 0.0 ? "_av_delta" : "_plain");
                         });

// ---------------------------------------------------------------------------------------------
// 5. Free decay of the first mode

struct DecayCase {
  const char* name;
  int particles_x;
  double beta;
  double settle_time;  // s
  double amplitude;    // m/s^2, peak of the pulse
  double duration;     // s of record (pulse and free decay)
  double tolerance;    // relative frequency error allowed
  double damping_max;  // bound on the measured damping ratio
  bool long_running = false;  // only with SLOSH_LONG_TESTS set (ctest -L long)
  int members = 1;     // ensemble members (perturbation seeds 0, 1, ...); the median is tested
  KernelType kernel = KernelType::kSpiky;
};
void PrintTo(const DecayCase& c, std::ostream* os) { *os << c.name; }

class SphFreeDecay : public ::testing::TestWithParam<DecayCase> {};

// A half-sine pulse a_g = A sin(pi t / 0.44 s) (0.44 s is half the first period) excites mainly
// mode 1 (A = 0.3 m/s^2: about 8 mm at the wall, k eta = 0.06, linear), then the liquid
// oscillates freely. The gauge at x = L/6 sits on the node of mode 3, so its zero crossings
// after t = 0.6 s give the first-mode frequency; linear theory gives f1 = 1.13131 Hz.
//
// Measured (frequency error, damping ratio; paper numerics unless settled):
//   60 x 15,  beta 2, A 0.3, 6 s:            +4.5%, 1.2%  (+4.4% to +5.0% over other windows)
//   120 x 30, beta 2, A 0.3, 3.5 s:          +3.7%, 0.3%  (dt halved)
//   60 x 15,  beta 4, A 0.3, 3.5 s:          +1.6%, 0.2%  (+1.2% over 4.5 s)
//   120 x 30, beta 4, A 0.3, 3.5 s:          +0.86%, 0.15% (dt halved; the paper's h; 148 s,
//                                            so only with ctest -L long)
//   60 x 15,  Wendland C2, beta 3, settled 0.5 s, A 0.1 (2 mm at L/6), 6 s:
//                                            +1.20%, 0.23%; seeds 1 and 2 +1.12%, +1.25%,
//                                            0.16%, 0.15% (beta 4: +0.57% to +0.70%,
//                                            0.03-0.09%)
//   60 x 15,  spiky, beta 2, settled 3 s, A 0.1: the unperturbed lattice +3.1%, 0.8%, seeds
//                                            1-4 +10.4%, +3.1%, +25.2%, +22.5% with damping
//                                            up to 5.7%: the settled spiky lattice yields
//                                            again (SphRest), so a 2 mm wave on it measures
//                                            round-off, and it is not a case here
//   (Wendland C2, beta 2, settled 0.5 s: +7.9%, 0.4%; at A 0.1 +7.1%, 0.15%; at 120 x 30
//   +8.7%, 0.6%)
// The small-amplitude case is the linear regime proper (k eta = 0.02, where the nonlinear
// frequency shift of Tadjbakhsh & Keller 1960 is 0.01%): its damping is the method's own, and
// it is bounded by 0.5%, the convective damping the design codes assume (ACI 350.3, API 650,
// ASCE 7, EN 1998-4; ../shared/THEORY.md section 4) and above the laminar value of this 2-D
// tank, 0.11%: a model that damped the linear first mode more would lower the sloshing height
// of a long record below the codes' own basis. At A = 0.3 the paper numerics damp more
// (0.8-1.2%, falling with resolution and with amplitude), so there 2% only bounds a gross
// dissipation; the frequency is what those cases measure.
// The paper numerics cannot be measured at A = 0.1: the stirring of the zigzag instability
// (SphRest) swamps a 2 mm wave. At A = 0.3 it can erupt early enough to swamp the 6 mm wave
// too, and whether it does depends on round-off: over the unperturbed lattice and five
// ensemble members (perturbation seeds 1-5), 60 x 15 at beta 2 measured +4.1% to +4.8% with the
// former pair loop (half list, scatter), and +4.3% to +4.9% five times but +12.4% (damping
// 6.4%) for the unperturbed lattice with the gather-only one; an earlier perturbation
// generator gave two such outliers in six for the former loop. So that case takes
// the median of three ensemble members: a property of the method, not of one round-off. The
// damping at A = 0.3 is mostly amplitude-dependent and falls with resolution.
// The bias does not fall when dx is halved at fixed beta = h/dx: it is the discretisation error
// of SPH sums with a fixed number of neighbours, which depends on h/dx only (Quinlan, Basa &
// Lastiwka 2006), not the smoothing error, which falls with h. It falls when h/dx grows (beta
// 3: +1.9%, 4: +1.2%; Wendland C2: +8.1%, +1.2%, +0.6% at beta 2, 3, 4). So the paper
// resolution meets 5% at A = 0.3, twice the resolution at the paper's beta does not meet 2%
// (it is asserted at 5%, the same bias), and 2% is asserted where the neighbour count is
// raised (beta 4, or Wendland C2 at beta 3, the kernel of the presets other than the paper's
// and of the reference scheme).
TEST_P(SphFreeDecay, FirstModeFrequencyMatchesLinearTheory) {
  const DecayCase& c = GetParam();
  if (c.long_running && !std::getenv("SLOSH_LONG_TESTS"))
    GTEST_SKIP() << c.name << " takes minutes: run ctest -L long (sets SLOSH_LONG_TESTS)";
  NumericsSpec n = numerics_at(c.particles_x, c.kernel, c.settle_time);
  n.beta = c.beta;
  const SimParams p = params_for(n);
  const double pulse = 0.44, duration = c.duration;
  const Accelerogram rec = record_of(duration, [&](double t) {
    return t < pulse ? c.amplitude * std::sin(kPi * t / pulse) : 0.0;
  });
  OutputSpec out;
  out.interval = 0.005;
  out.probes = {{"sixth", p.tank.length / 6.0}};
  std::vector<FreeOscillation> members;
  for (int m = 0; m < c.members; ++m) {
    RunControl control;
    control.perturbation_seed = static_cast<std::uint64_t>(m);
    const RunResult r = run_sph(p, rec, out, control);
    ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
    members.push_back(analyse_free_oscillation(r.time, r.probes[0].elevation, 0.6));
  }
  std::sort(members.begin(), members.end(), [](const FreeOscillation& a, const FreeOscillation& b) {
    return a.frequency < b.frequency;
  });
  const FreeOscillation osc = members[members.size() / 2];  // the median member
  const double f1 = f1_paper();
  std::printf(
      "[ measured ] %s: f = %.4f Hz (f1 = %.4f Hz, %+.2f%%), damping ratio %.4f, "
      "%d crossings, first peak %.2f mm\n",
      c.name, osc.frequency, f1, 100.0 * (osc.frequency / f1 - 1.0), osc.damping_ratio,
      osc.crossings, 1e3 * osc.first_peak);
  ASSERT_GE(osc.crossings, 6);
  EXPECT_GT(osc.first_peak, 0.2 * p.dx);  // a wave well above the gauge noise at rest
  EXPECT_NEAR(osc.frequency / f1, 1.0, c.tolerance);
  EXPECT_LT(osc.damping_ratio, c.damping_max);
}

INSTANTIATE_TEST_SUITE_P(
    SphResolutions, SphFreeDecay,
    ::testing::Values(DecayCase{"nx60_beta2", 60, 2.0, 0.0, 0.3, 6.0, 0.05, 0.02, false, 3},
                      DecayCase{"nx120_beta2", 120, 2.0, 0.0, 0.3, 3.5, 0.05, 0.02},
                      DecayCase{"nx60_beta4", 60, 4.0, 0.0, 0.3, 3.5, 0.02, 0.02},
                      // the linear regime proper, on the lattice that stays at rest (SphRest)
                      DecayCase{"nx60_wendland_beta3_settled_small", 60, 3.0, 0.5, 0.1, 6.0, 0.02,
                                0.005, false, 1, KernelType::kWendlandC2},
                      // twice the resolution per axis with the paper's smoothing length h
                      DecayCase{"nx120_beta4", 120, 4.0, 0.0, 0.3, 3.5, 0.02, 0.02, true}),
    [](const ::testing::TestParamInfo<DecayCase>& info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------------
// 6. Harmonic forcing off resonance

// a_g = A s(t) sin(2 pi f t) with f = 0.7 f1, A = 0.25 m/s^2 and a sin^2 ramp s over the first
// two periods, 7 s. Linear theory (run_linear on the same record, damping ratio 1%) gives 9.07
// mm at the left wall (k eta = 0.07, eta/h = 0.09: linear). Over the last four periods the
// components at f and at the free first mode are fitted together, the free one at each model's
// own frequency (fit_forced): the ramp leaves a free oscillation, 2.6 mm in the linear model and
// 1.1-2.2 mm in SPH, which a fit at f alone takes partly in (it reads the linear model 3.1%
// high, 9.36 mm against 9.08 mm, and SPH less so, since SPH damps the free mode more: a bias of
// about 2-3% against SPH from the reference itself).
// The off-resonance harmonic case for given numerics and ensemble member: the SPH and linear
// forced components at f.
struct HarmonicResponse {
  Harmonic sph, linear;
  double dx = 0.0;
};
HarmonicResponse harmonic_response(const NumericsSpec& numerics, std::uint64_t member = 0) {
  const double f = 0.7 * f1_paper(), period = 1.0 / f, amp = 0.25, duration = 7.0;
  const double cycles = 4.0;
  const Accelerogram rec = record_of(duration, [&](double t) {
    const double ramp = t < 2.0 * period ? std::pow(std::sin(0.25 * kPi * t / period), 2) : 1.0;
    return amp * ramp * std::sin(2 * kPi * f * t);
  });
  const SimParams p = derive_params(TankSpec{}, FluidSpec{}, numerics, amp);
  OutputSpec out;
  out.interval = 0.005;
  out.probes = {{"left", 0.5 * p.dx}};
  RunControl control;
  control.perturbation_seed = member;
  const RunResult sph = run_sph(p, rec, out, control);
  EXPECT_EQ(sph.status, RunStatus::kSucceeded) << sph.reason;
  LinearSpec lin;
  lin.damping_ratio = 0.01;
  const RunResult linear = run_linear(p.tank, p.fluid, lin, rec, out);
  const double t0 = duration - cycles * period, f1 = f1_paper();
  HarmonicResponse r;
  // the free mode at each model's own frequency (fit_forced: SPH's is a few % stiff)
  double sph_free = 0.0, linear_free = 0.0;
  r.sph = fit_forced(sph.time, sph.probes[0].elevation, f, f1, t0, duration, &sph_free);
  r.linear = fit_forced(linear.time, linear.probes[0].elevation, f, f1, t0, duration, &linear_free);
  r.dx = p.dx;
  const double sph_alone = fit_harmonic(sph.time, sph.probes[0].elevation, f, t0, duration).amplitude;
  const double linear_alone =
      fit_harmonic(linear.time, linear.probes[0].elevation, f, t0, duration).amplitude;
  std::printf(
      "[ measured ] harmonic f = %.4f Hz, member %llu: SPH %.3f mm, linear %.3f mm (ratio %.4f), "
      "phase difference %+.3f rad (free modes at %.4f and %.4f f1); by a fit at f alone SPH "
      "%.3f mm, linear %.3f mm (ratio %.4f)\n",
      f, static_cast<unsigned long long>(member), 1e3 * r.sph.amplitude, 1e3 * r.linear.amplitude,
      r.sph.amplitude / r.linear.amplitude, wrap_angle(r.sph.phase - r.linear.phase),
      sph_free / f1, linear_free / f1, 1e3 * sph_alone, 1e3 * linear_alone,
      sph_alone / linear_alone);
  return r;
}

// The paper's kernel and integrator at 60 across with beta = h/dx = 4, three ensemble members.
// The bound: at these numerics the SPH first mode is 1.6% stiff (SphFreeDecay nx60_beta4), which
// lowers the mode-1 amplification 1/(1 - (f/f1)^2) by 2.9%, so the forced amplitude is to lie
// between linear theory with that stiffness (ratio 0.971) and linear theory itself (1), each end
// widened by three standard errors of the members' mean (the round-off spread of the method,
// measured in the test). The phase: below resonance the phase lag of a mode is
// atan(2 zeta r / (1 - r^2)), 0.028 rad for the linear reference's zeta = 1% at r = 0.7 and less
// for SPH's smaller damping, so the difference is bounded by 0.028 rad plus three standard
// errors. Measured: ratios 0.9895, 0.9836, 0.9948 (mean 0.9893, standard error 0.0033), phases
// -0.006 to -0.001 rad; the free modes fitted at 1.025-1.0275 f1 for SPH, 1.0025 f1 for the
// linear model.
// The paper numerics (beta 2) are not asserted here: with the free mode fitted at a fixed
// 1.045 f1, 8 members measured a ratio of 0.881 (sd 0.030, standard error 0.011), of which the
// +4.5% first-mode stiffness at beta 2 explains 0.925; the remaining 4-5% is a disagreement of
// the paper numerics with linear theory at 4 standard errors, the same at gauges from the wall
// to L/4, so not the gauge's (docs/accuracy.md, section 1).
TEST(SphHarmonic, OffResonanceResponseMatchesLinearModel) {
  NumericsSpec n = numerics_at(60);
  n.beta = 4.0;
  const double f = 0.7, stiff = 1.016;  // f/f1; the SPH first mode's frequency over f1
  const double biased = (1.0 - f * f) / (1.0 - f * f / (stiff * stiff));
  constexpr int kMembers = 3;
  std::vector<double> ratio, phase;
  double dx = 0.0, linear_amplitude = 0.0;
  for (int m = 0; m < kMembers; ++m) {
    const HarmonicResponse r = harmonic_response(n, static_cast<std::uint64_t>(m));
    ratio.push_back(r.sph.amplitude / r.linear.amplitude);
    phase.push_back(wrap_angle(r.sph.phase - r.linear.phase));
    dx = r.dx;
    linear_amplitude = r.linear.amplitude;
  }
  auto mean_and_error = [](const std::vector<double>& v) {
    double mean = 0.0, var = 0.0;
    for (double x : v) mean += x / double(v.size());
    for (double x : v) var += (x - mean) * (x - mean) / double(v.size() - 1);
    return std::pair<double, double>{mean, std::sqrt(var / double(v.size()))};
  };
  const auto [r_mean, r_error] = mean_and_error(ratio);
  const auto [p_mean, p_error] = mean_and_error(phase);
  std::printf("[ measured ] beta 4: ratio %.4f +- %.4f (bounds %.4f .. 1), phase %+.4f +- %.4f rad\n",
              r_mean, r_error, biased, p_mean, p_error);
  EXPECT_GT(linear_amplitude, 0.5 * dx);  // resolvable: more than half a particle spacing
  EXPECT_GT(r_mean, biased - 3.0 * r_error);
  EXPECT_LT(r_mean, 1.0 + 3.0 * r_error);
  EXPECT_LT(std::abs(p_mean), std::atan(2.0 * 0.01 * f / (1.0 - f * f)) + 3.0 * p_error);
}

// The same case with the numerics of the "fast" preset (api/src/job.cpp): Wendland C2 at
// beta 3, 30 across, settled 0.5 s, the symplectic integrator with the automatic step and the
// hydrostatic density diffusion (delta 0.1, Fourtakas et al. 2019). Measured ratio 0.9868 with
// the free mode fitted beside the forced one (0.9724 by a fit at f alone, which reads the
// linear reference's free oscillation as forced response), phase -0.002 rad, in under a
// second. Asserted: the preset's documented 5 %.
TEST(SphHarmonic, FastPresetNumericsWithinFivePercent) {
  NumericsSpec n;
  n.kernel = KernelType::kWendlandC2;
  n.integrator = Integrator::kSymplectic;
  n.time_step = TimeStepMode::kAuto;
  n.particles_x = 30;
  n.beta = 3.0;
  n.settle_time = 0.5;
  n.density_diffusion = 0.1;
  n.diffusion_form = DiffusionForm::kFourtakas;
  const HarmonicResponse r = harmonic_response(n);
  EXPECT_NEAR(r.sph.amplitude / r.linear.amplitude, 1.0, 0.05);
  EXPECT_LT(std::abs(wrap_angle(r.sph.phase - r.linear.phase)), 0.1);
}

// ---------------------------------------------------------------------------------------------
// 7. The paper case: El Centro

// The first 3 s of I-ELC180 scaled to PGA 0.2457 g (seed section 3), paper numerics: the run
// succeeds, keeps every particle and stays within the density-deviation limit.
TEST(SphElCentro, PaperCaseRunsThreeSecondsWithoutDivergence) {
  const std::string path = std::string(SLOSH_SHARED_DIR) + "/data/ground_motions/I-ELC180.AT2";
  std::ifstream in(path);
  if (!in) GTEST_SKIP() << path << " not available";
  // PEER AT2: four header lines, then values in g at dt = 0.01 s
  std::string line;
  for (int k = 0; k < 4; ++k) std::getline(in, line);
  std::vector<double> accel;
  for (double a; in >> a;) accel.push_back(a * kGravity);
  ASSERT_GT(accel.size(), 300u);
  const Accelerogram full = Accelerogram::uniform(0.01, accel, 0.0, "I-ELC180");
  const double pga = full.info().pga;
  ASSERT_GT(pga, 0.0);
  const Accelerogram rec = full.scaled(0.2457 * kGravity / pga).window(0.0, 3.0);

  const SimParams p = params_for(NumericsSpec{});
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.5 * p.dx}, {"right", p.tank.length - 0.5 * p.dx}};
  const RunResult r = run_sph(p, rec, out);
  ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
  EXPECT_NEAR(r.end_time, 3.0, 1e-6);
  EXPECT_EQ(r.diagnostics.mass_final, r.diagnostics.mass_initial);
  EXPECT_LT(r.diagnostics.max_density_deviation, p.numerics.max_density_deviation);
  EXPECT_GT(r.probes[0].peak.max, 0.005);  // the record does move the liquid
  std::printf(
      "[ measured ] El Centro 3 s: density deviation %.3f, left peak %.1f mm at %.2f s, "
      "max speed %.3f m/s\n",
      r.diagnostics.max_density_deviation, 1e3 * r.probes[0].peak.max, r.probes[0].peak.t_max,
      r.diagnostics.max_speed);
}

}  // namespace
}  // namespace slosh::core
