#include "slosh/core/code_check.hpp"

#include <cmath>
#include <numbers>

#include "slosh/core/linear_model.hpp"

namespace slosh::core {

CodeCheck code_check(const TankSpec& tank, const FluidSpec& fluid, const Accelerogram& record) {
  constexpr double kConvectiveDamping = 0.005;  // the codes' 0.5% (THEORY.md section 4)
  const double L = tank.length, h = tank.fill_height, pi = std::numbers::pi;
  CodeCheck c;
  c.mass = fluid.density * L * tank.breadth * h;
  // ACI 350.3 / Housner (THEORY.md 3.1)
  const double ri = 0.866 * L / h;
  const double x = 3.16 * h / L;
  c.impulsive_mass = c.mass * std::tanh(ri) / ri;
  c.convective_mass = c.mass * 0.264 * (L / h) * std::tanh(x);
  c.impulsive_height = h * (L / h < 1.333 ? 0.5 - 0.09375 * L / h : 0.375);
  c.convective_height = h * (1.0 - (std::cosh(x) - 1.0) / (x * std::sinh(x)));
  c.impulsive_height_ibp = h * (ri / (2.0 * std::tanh(ri)) - 0.125);
  c.convective_height_ibp = h * (1.0 - (std::cosh(x) - 2.01) / (x * std::sinh(x)));
  const double lambda = std::sqrt(3.16 * kGravity * std::tanh(x));
  c.convective_period = 2.0 * pi * std::sqrt(L) / lambda;
  const double wc = 2.0 * pi / c.convective_period;
  c.convective_stiffness = c.convective_mass * wc * wc;
  // exact first mode and the record's spectrum
  c.first_mode_period = 2.0 * pi / sloshing_omega(L, h, 1);
  c.sa_first_mode =
      spectral_acceleration(record, c.first_mode_period, kConvectiveDamping) / kGravity;
  c.sa_convective =
      spectral_acceleration(record, c.convective_period, kConvectiveDamping) / kGravity;
  // wall sloshing heights: exact first mode P_1 S_d = 4L/(pi^2) S_a/g (THEORY.md 1.3), and ACI
  c.sloshing_height_first_mode = 4.0 * L / (pi * pi) * c.sa_first_mode;
  c.sloshing_height_aci = 0.5 * L * c.sa_convective;
  c.freeboard = tank.height - h;
  c.freeboard_ok = c.sloshing_height_aci < c.freeboard;
  return c;
}

AciLoads aci_loads(const TankSpec& tank, const FluidSpec& fluid, const CodeCheck& c,
                   const Accelerogram& record, const Accelerogram* vertical,
                   const std::vector<PressureProbe>& gauges) {
  const double B = tank.breadth, H = tank.fill_height, rho = fluid.density;
  AciLoads a;
  a.impulsive_shear = c.impulsive_mass / B * record.info().pga;
  a.convective_shear = c.convective_mass / B * c.sa_convective * kGravity;
  a.base_shear = std::hypot(a.impulsive_shear, a.convective_shear);
  a.moment_ebp = std::hypot(a.impulsive_shear * c.impulsive_height,
                            a.convective_shear * c.convective_height);
  a.moment_ibp = std::hypot(a.impulsive_shear * c.impulsive_height_ibp,
                            a.convective_shear * c.convective_height_ibp);
  a.vertical_accel_g = vertical ? vertical->info().pga_g : 0.0;
  // Housner's linear distribution of a wall force P/2 acting at height hp, Pa at height y
  auto distribution = [H](double force, double hp, double y) {
    if (y > H) return 0.0;
    return 0.5 * force * (4.0 * H - 6.0 * hp - (6.0 * H - 12.0 * hp) * y / H) / (H * H);
  };
  for (const PressureProbe& g : gauges) {
    if (g.wall != Wall::kLeft && g.wall != Wall::kRight) continue;
    AciGaugePressure p;
    p.name = g.name;
    p.at = g.at;
    p.hydrostatic = g.at < H ? rho * kGravity * (H - g.at) : 0.0;
    p.impulsive = distribution(a.impulsive_shear, c.impulsive_height, g.at);
    p.convective = distribution(a.convective_shear, c.convective_height, g.at);
    p.vertical = a.vertical_accel_g * p.hydrostatic;
    p.combined = std::sqrt(p.impulsive * p.impulsive + p.convective * p.convective +
                           p.vertical * p.vertical);
    a.gauges.push_back(p);
  }
  a.clauses =
      "ACI 350.3-06 (clause numbers as recalled in THEORY.md 3.1 and 3.4, unverified): 4.1.1 "
      "impulsive and convective forces P_i, P_c (elastic: I = 1, R = 1; the impulsive mass "
      "with the record's PGA, the convective with its 0.5 %-damped S_a(T_c)); 4.1.2 SRSS base "
      "shear; 4.2 EBP moment with h_i, h_c; 4.3 IBP moment with h_i', h_c'; 5.3 Housner's linear "
      "distributions of P_i/2 and P_c/2 along each wall; 4.1.4 vertical p_vy = (a_v/g) q_hy; "
      "SRSS of the three pressures";
  return a;
}

}  // namespace slosh::core
