#include "slosh/core/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/integrator.hpp"

namespace slosh::core {

double TimeStepLimits::dt() const { return std::min({acoustic, body_force, viscous}); }

TimeStepLimits time_step_limits(Integrator integrator, double h, double c0, double nu,
                                double max_speed, double max_acceleration) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double courant = integrator_for(integrator).courant();
  TimeStepLimits l;
  l.acoustic = courant * h / (c0 + max_speed);
  l.body_force = max_acceleration > 0.0 ? TimeStepLimits::kForce * std::sqrt(h / max_acceleration)
                                        : inf;
  l.viscous = nu > 0.0 ? TimeStepLimits::kViscous * h * h / nu : inf;
  return l;
}

SimParams derive_params(const TankSpec& tank, const FluidSpec& fluid, const NumericsSpec& numerics,
                        double peak_ground_acceleration) {
  SimParams p;
  p.tank = tank;
  p.fluid = fluid;
  p.numerics = numerics;
  // lattice: dx = L / N_x, dy = h_l / N_y (seed section 3.3)
  p.nx = numerics.particles_x;
  p.dx = tank.length / p.nx;
  p.ny = numerics.particles_y > 0
             ? numerics.particles_y
             : static_cast<int>(std::clamp(std::round(tank.fill_height / p.dx), 1.0, 1e9));
  p.dy = tank.fill_height / p.ny;
  // saturates instead of overflowing; the API rejects such counts before any run
  p.particles = static_cast<int>(std::min<std::int64_t>(
      std::int64_t{p.nx} * p.ny, std::numeric_limits<int>::max()));
  // h = max(h_x, h_y) with h_x = beta L / N_x, h_y = beta h_l / N_y (seed section 2.1)
  p.h = numerics.beta * std::max(p.dx, p.dy);
  p.mass = fluid.density * p.dx * p.dy;
  // Tait stiffness B = 200 rho0 g h_l / gamma (seed eq. 13); c0^2 = gamma B / rho0
  p.b_tait = numerics.b_coefficient * fluid.density * kGravity * tank.fill_height / numerics.gamma;
  p.c0 = std::sqrt(numerics.gamma * p.b_tait / fluid.density);
  p.nu = fluid.viscosity / fluid.density;
  p.dt = numerics.dt;
  if (numerics.time_step == TimeStepMode::kAuto) {
    // the liquid at rest under gravity and the record's peak acceleration, with flow speeds up to
    // the 0.1 c0 that weak compressibility assumes (Monaghan 1994)
    const double f = std::hypot(kGravity, peak_ground_acceleration);
    p.dt = numerics.dt_safety * time_step_limits(numerics.integrator, p.h, p.c0, p.nu, 0.1 * p.c0, f).dt();
  }
  p.bounce_range = numerics.bounce_distance * p.dx;
  return p;
}

const char* to_string(KernelType kernel) {
  switch (kernel) {
    case KernelType::kSpiky: return "spiky";
    case KernelType::kWendlandC2: return "wendland_c2";
  }
  return "?";
}

const char* to_string(Integrator integrator) { return integrator_for(integrator).name(); }

const char* to_string(TimeStepMode mode) {
  switch (mode) {
    case TimeStepMode::kFixed: return "fixed";
    case TimeStepMode::kAuto: return "auto";
  }
  return "?";
}

const char* to_string(DiffusionForm form) {
  switch (form) {
    case DiffusionForm::kMolteniColagrossi: return "molteni_colagrossi";
    case DiffusionForm::kFourtakas: return "fourtakas";
  }
  return "?";
}

}  // namespace slosh::core
