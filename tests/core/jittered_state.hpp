#pragma once
// A deterministic pseudo-random SPH state for the tests of the pair interactions.

#include <cstdint>

#include "slosh/core/sph.hpp"

namespace slosh::core {

/// The initial lattice jittered by up to 0.3 of the spacing, random velocities up to 0.1 m/s
/// and densities within 1% of rho0, with their Tait pressures; a linear congruential
/// generator from `seed`.
inline SimState jittered_state(const SimParams& p, std::uint32_t seed) {
  SimState s = make_initial_state(p);
  auto next = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return double(seed >> 8) / double(1u << 24) * 2.0 - 1.0;  // in [-1, 1)
  };
  for (int k = 0; k < p.particles; ++k) {
    s.particles.x[k] += 0.3 * p.dx * next();
    s.particles.y[k] += 0.3 * p.dy * next();
    s.particles.u[k] = 0.1 * next();
    s.particles.v[k] = 0.1 * next();
    s.particles.rho[k] = p.fluid.density * (1.0 + 0.01 * next());
    s.particles.p[k] = tait_pressure(p, s.particles.rho[k]);
  }
  return s;
}

}  // namespace slosh::core
