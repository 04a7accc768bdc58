#pragma once
// The wall treatment of the seed paper (internal to slosh_core), one type: mirrored ghost
// particles (seed eq. 14) and bounce-back (seed eq. 15). A second treatment (for example a
// modified dynamic boundary) is a second type of the same shape in a file of its own.

#include "slosh/core/sph.hpp"

namespace slosh::core::sph {

struct MirroredGhosts {
  // Mirrored ghosts of the particles within `band` (h plus the skin) of each wall (seed eq.
  // 14): same density and pressure, normal velocity reversed, tangential velocity kept (free
  // slip). Corner ghosts are point mirrors with both components reversed, so that a particle
  // in a corner sees a full kernel support. Fills `ghosts` (sized for the most a state can
  // have, ghost_capacity()), taking the particles in the order of their ids (slot_of_id: the
  // slot of each), so that the ghosts and their order do not depend on where the particles
  // are stored.
  static void build(const SimParams& p, const Particles& fluid, const int* slot_of_id,
                    WallGhosts& ghosts, double band);

  // p / rho^2 of fluid and ghosts into the sorted records (mat[4 a + 2]). Ghosts take the
  // pressure of their source (seed eq. 14) or, with hydrostatic_ghosts, that pressure plus
  // rho f . (x_ghost - x_source) for the body force f = (-a_g.x, -(g + a_g.y)), so that a liquid in
  // hydrostatic equilibrium sees the same pressure gradient across the wall as inside it.
  static void gather_pressure(const SimParams& p, SimState& s, GroundAccel a_g);

  // The same for the ghost at sorted position a, whose source is fluid slot src, under the body
  // force (fx, fy) in m/s^2; its position already gathered.
  static double ghost_p_rho2(const SimParams& p, const SimState& s, double fx, double fy, int a,
                             int src) {
    const double rho = s.particles.rho[src], pres = s.particles.p[src];
    if (!p.numerics.hydrostatic_ghosts) return pres / (rho * rho);
    const double* q = s.neighbours.kin.data() + 4 * a;
    const double pg =
        pres + rho * (fx * (q[0] - s.particles.x[src]) + fy * (q[1] - s.particles.y[src]));
    return pg / (rho * rho);
  }

  // Bounce-back (seed eq. 15): within br of a wall of the L x H tank, a velocity component
  // toward it is reversed and scaled by the restitution e. Returns whether any component was.
  // The constants come as values, hoisted out of the particle loop by the caller.
  // (Branch-free, so that the particle loops that call it stay straight.) T is double, or a
  // GCC vector of doubles for several particles at once (then the result is a lane mask).
  template <class T>
  static auto bounce_back(double br, double e, double L, double H, T x, T y, T& u, T& v) {
    const auto bx = ((x < br) & (u < 0.0)) | ((x > L - br) & (u > 0.0));
    const auto by = ((y < br) & (v < 0.0)) | ((y > H - br) & (v > 0.0));
    u = bx ? -e * u : u;
    v = by ? -e * v : v;
    return bx | by;
  }
};

}  // namespace slosh::core::sph
