// The code check: Housner / ACI 350.3 figures against THEORY.md section 6, the spectrum against a
// closed form, and the first-mode sloshing height against the linear model.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "slosh/core/code_check.hpp"
#include "slosh/core/linear_model.hpp"

namespace slosh::core {
namespace {

constexpr double kPi = std::numbers::pi;

Accelerogram harmonic(double amplitude, double frequency, double duration, double dt) {
  std::vector<double> a(static_cast<std::size_t>(std::lround(duration / dt)) + 1);
  for (std::size_t k = 0; k < a.size(); ++k)
    a[k] = amplitude * std::sin(2.0 * kPi * frequency * dt * double(k));
  return Accelerogram::uniform(dt, std::move(a));
}

// THEORY.md section 6, L = 0.4 m, h = 0.1 m, per metre of breadth (m = 40 kg).
TEST(CodeCheck, HousnerAciFiguresOfTheWorkedExample) {
  TankSpec tank;
  tank.length = 0.4;
  tank.height = 0.4;
  tank.fill_height = 0.1;
  tank.breadth = 1.0;
  const CodeCheck c = code_check(tank, FluidSpec{}, harmonic(0.1, 1.0, 5.0, 0.01));
  EXPECT_NEAR(c.mass, 40.0, 1e-12);
  EXPECT_NEAR(c.impulsive_mass / c.mass, 0.28812, 5e-5);
  EXPECT_NEAR(c.convective_mass / c.mass, 0.69528, 5e-5);
  EXPECT_NEAR(c.impulsive_height / 0.1, 0.375, 1e-12);
  EXPECT_NEAR(c.convective_height / 0.1, 0.52448, 5e-5);
  EXPECT_NEAR(c.impulsive_height_ibp / 0.1, 1.61040, 5e-5);
  EXPECT_NEAR(c.convective_height_ibp / 0.1, 1.98597, 5e-5);
  EXPECT_NEAR(c.convective_period, 0.87960, 5e-5);
  EXPECT_NEAR(c.convective_stiffness, 1419.1, 0.1);
  EXPECT_NEAR(c.first_mode_period, 0.88393, 5e-5);
  EXPECT_DOUBLE_EQ(c.freeboard, 0.3);
}

// At resonance the steady amplitude of x'' + 2 zeta w x' + w^2 x = A sin(w t) is A/(2 zeta w^2),
// so S_a = A/(2 zeta); 60 periods at zeta = 5% leave the transient at e^-19.
TEST(CodeCheck, SpectralAccelerationAtResonance) {
  const double A = 0.5, f = 1.25, zeta = 0.05;
  const Accelerogram rec = harmonic(A, f, 60.0 / f, 0.002);
  EXPECT_NEAR(spectral_acceleration(rec, 1.0 / f, zeta), A / (2.0 * zeta), 2e-3 * A / (2.0 * zeta));
  // far from resonance, a stiff oscillator follows the ground: S_a -> max |a_g|
  EXPECT_NEAR(spectral_acceleration(rec, 0.01, zeta), A, 2e-3 * A);
}

// The exact first-mode wall height 4L/pi^2 S_a(T1)/g is the linear model with one mode.
TEST(CodeCheck, FirstModeHeightIsTheOneModeLinearPeak) {
  TankSpec tank;
  tank.length = 0.4;
  tank.height = 0.4;
  tank.fill_height = 0.1;
  const Accelerogram rec = harmonic(0.2, 0.9, 20.0, 0.005);
  const CodeCheck c = code_check(tank, FluidSpec{}, rec);
  LinearSpec spec;
  spec.damping_ratio = 0.005;
  spec.modes = 1;
  OutputSpec out;
  out.interval = 0.005;
  out.probes = {{"left", 0.0}};
  const RunResult r = run_linear(tank, FluidSpec{}, spec, rec, out);
  const double peak = std::max(r.probes[0].peak.max, -r.probes[0].peak.min);
  EXPECT_NEAR(c.sloshing_height_first_mode, peak, 2e-3 * peak);
  EXPECT_GT(peak, 0.001);
  // ACI's (L/2) S_a/g is about 1/0.811 of the exact first mode (THEORY.md 3.1)
  EXPECT_NEAR(c.sloshing_height_aci / c.sloshing_height_first_mode, 1.0 / 0.8106, 0.05);
}

// The ACI 350.3 loads of the worked example (THEORY.md section 6, per metre of breadth, here a
// breadth of 2 m to check the division by it): the impulsive mass 11.52 kg/m times the PGA, the
// convective 27.81 kg/m times S_a(T_c), their SRSS, the moments at the EBP and IBP heights;
// Housner's wall distributions integrate to half of each force and act at its height (Simpson
// over 101 gauges, exact for the linear profiles), and the vertical pressure is the peak a_v/g
// times the hydrostatic one.
TEST(CodeCheck, AciLoadsOfTheWorkedExample) {
  TankSpec tank;
  tank.length = 0.4;
  tank.height = 0.4;
  tank.fill_height = 0.1;
  tank.breadth = 2.0;
  const Accelerogram rec = harmonic(0.5, 1.0, 5.0, 0.01);
  const Accelerogram vertical = harmonic(0.2 * kGravity, 3.0, 5.0, 0.01);
  const CodeCheck c = code_check(tank, FluidSpec{}, rec);
  const int n = 100;
  std::vector<PressureProbe> gauges;
  for (int k = 0; k <= n; ++k) gauges.push_back({std::to_string(k), Wall::kLeft, 0.1 * k / n});
  gauges.push_back({"floor", Wall::kBottom, 0.2});  // no distribution on the bottom
  const AciLoads a = aci_loads(tank, FluidSpec{}, c, rec, &vertical, gauges);
  const double pga = rec.info().pga, sa = c.sa_convective * kGravity;
  EXPECT_NEAR(a.impulsive_shear, 0.28812 * 40.0 * pga, 5e-5 * 40.0 * pga);
  EXPECT_NEAR(a.convective_shear, 0.69528 * 40.0 * sa, 5e-5 * 40.0 * sa);
  EXPECT_DOUBLE_EQ(a.base_shear, std::hypot(a.impulsive_shear, a.convective_shear));
  EXPECT_DOUBLE_EQ(a.moment_ebp, std::hypot(a.impulsive_shear * c.impulsive_height,
                                            a.convective_shear * c.convective_height));
  EXPECT_DOUBLE_EQ(a.moment_ibp, std::hypot(a.impulsive_shear * c.impulsive_height_ibp,
                                            a.convective_shear * c.convective_height_ibp));
  EXPECT_NEAR(a.vertical_accel_g, 0.2, 1e-3);  // the sampled sine's peak
  ASSERT_EQ(a.gauges.size(), std::size_t(n + 1));
  double fi = 0.0, fc = 0.0, mi = 0.0, mc = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n ? 1.0 : k % 2 ? 4.0 : 2.0) * 0.1 / (3.0 * n);
    const AciGaugePressure& g = a.gauges[k];
    fi += w * g.impulsive;
    fc += w * g.convective;
    mi += w * g.impulsive * g.at;
    mc += w * g.convective * g.at;
    EXPECT_NEAR(g.vertical, a.vertical_accel_g * 1000.0 * kGravity * (0.1 - g.at), 1e-9);
    EXPECT_NEAR(g.combined, std::sqrt(g.impulsive * g.impulsive + g.convective * g.convective +
                                      g.vertical * g.vertical), 1e-9);
  }
  EXPECT_NEAR(fi, a.impulsive_shear / 2.0, 1e-9);
  EXPECT_NEAR(fc, a.convective_shear / 2.0, 1e-9);
  EXPECT_NEAR(mi / fi, c.impulsive_height, 1e-9);
  EXPECT_NEAR(mc / fc, c.convective_height, 1e-9);
  EXPECT_FALSE(a.clauses.empty());
}

}  // namespace
}  // namespace slosh::core
