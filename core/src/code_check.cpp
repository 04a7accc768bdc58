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

}  // namespace slosh::core
