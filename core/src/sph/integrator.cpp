// The table of integrators, the fixed-step entry point and the settling phase.

#include <algorithm>
#include <cassert>
#include <cmath>

#include "slosh/core/integrator.hpp"

namespace slosh::core {
namespace sph {
const TimeIntegrator& ab4_crank_nicolson();  // ab4_crank_nicolson.cpp
const TimeIntegrator& stormer_verlet();      // symplectic.cpp
}  // namespace sph

const TimeIntegrator& integrator_for(Integrator kind) {
  switch (kind) {
    case Integrator::kAdamsBashforth4: return sph::ab4_crank_nicolson();
    case Integrator::kSymplectic: return sph::stormer_verlet();
  }
  assert(false && "an Integrator without a type");
  return sph::ab4_crank_nicolson();
}

StepStatus step(const SimParams& p, SimState& s, GroundAccel a_g) {
  return integrator_for(p.numerics.integrator).advance(p, s, p.dt, a_g, a_g);
}

StepStatus settle(const SimParams& p, SimState& s, const std::atomic<bool>* cancel) {
  const std::int64_t steps = std::llround(p.numerics.settle_time / p.dt);
  if (steps <= 0) return {};
  assert(p.numerics.settle_damping_time > 0.0);
  const double damping = std::exp(-p.dt / p.numerics.settle_damping_time);
  const TimeIntegrator& integrator = integrator_for(p.numerics.integrator);
  for (std::int64_t k = 0; k < steps; ++k) {
    if ((k & 255) == 0 && cancel && cancel->load(std::memory_order_relaxed))
      return {false, "cancelled while settling"};
    StepStatus status = integrator.advance(p, s, p.dt, 0.0, 0.0);
    if (!status.ok) {
      status.reason = "while settling: " + status.reason;
      return status;
    }
    for (int i = 0; i < p.particles; ++i) {
      s.particles.u[i] *= damping;
      s.particles.v[i] *= damping;
    }
  }
  // restart at rest from the settled positions and densities
  std::fill(s.particles.u.begin(), s.particles.u.end(), 0.0);
  std::fill(s.particles.v.begin(), s.particles.v.end(), 0.0);
  std::visit([](auto& data) { data.restart(); }, s.integrator);
  s.time = 0.0;
  s.step = 0;
  s.diagnostics.max_density_deviation = 0.0;
  s.diagnostics.bounce_events = 0;
  std::fill(s.diagnostics.bounced.begin(), s.diagnostics.bounced.end(), std::uint8_t{0});
  return {};
}

}  // namespace slosh::core
