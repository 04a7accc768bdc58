#include "sph/walls.hpp"

#include <cassert>

#include "slosh/core/accelerogram.hpp"

namespace slosh::core::sph {

void MirroredGhosts::build(const SimParams& p, const Particles& fluid, const int* slot_of_id,
                           WallGhosts& ghosts, double band) {
  const double L = p.tank.length, H = p.tank.height;
  const bool corners = p.numerics.corner_ghosts;
  ghosts.count = 0;
  auto add = [&ghosts](int source, double sx, double ox, double sy, double oy) {
    const int g = ghosts.count++;
    assert(g < static_cast<int>(ghosts.source.size()));
    ghosts.source[g] = source;
    ghosts.sign_x[g] = sx;
    ghosts.offset_x[g] = ox;
    ghosts.sign_y[g] = sy;
    ghosts.offset_y[g] = oy;
  };
  for (int j = 0; j < p.particles; ++j) {
    const int i = slot_of_id[j];
    const double x = fluid.x[i], y = fluid.y[i];
    const bool left = x < band, right = x > L - band, bottom = y < band, top = y > H - band;
    // (sign_x, offset_x, sign_y, offset_y) of the mirror across each wall, then each corner
    if (left) add(i, -1.0, 0.0, 1.0, 0.0);
    if (right) add(i, -1.0, 2.0 * L, 1.0, 0.0);
    if (bottom) add(i, 1.0, 0.0, -1.0, 0.0);
    if (top) add(i, 1.0, 0.0, -1.0, 2.0 * H);
    if (!corners) continue;
    if (left && bottom) add(i, -1.0, 0.0, -1.0, 0.0);
    if (right && bottom) add(i, -1.0, 2.0 * L, -1.0, 0.0);
    if (left && top) add(i, -1.0, 0.0, -1.0, 2.0 * H);
    if (right && top) add(i, -1.0, 2.0 * L, -1.0, 2.0 * H);
  }
}

void MirroredGhosts::gather_pressure(const SimParams& p, SimState& s, GroundAccel a_g) {
  const Particles& fluid = s.particles;
  NeighbourLists& nl = s.neighbours;
  const int n = p.particles;
  const double fx = -a_g.x, fy = -(kGravity + a_g.y);  // m/s^2, the tank frame's body force
  const double* __restrict rho = fluid.rho.data();
  const double* __restrict pres = fluid.p.data();
  double* __restrict prr = nl.p_rho2.data();
  for (int k = 0; k < n; ++k) prr[k] = pres[k] / (rho[k] * rho[k]);  // on vectors
  for (int r = 0; r < n; ++r) nl.mat[4 * nl.group_rows[r] + 2] = prr[r];  // row r in slot r
  for (int j = 0; j < s.ghosts.count; ++j) {
    const int a = nl.ghost_slots[j];
    nl.mat[4 * a + 2] = ghost_p_rho2(p, s, fx, fy, a, s.ghosts.source[nl.order[a] - n]);
  }
}

}  // namespace slosh::core::sph
