#include "sph/walls.hpp"

#include <cassert>

#include "slosh/core/accelerogram.hpp"

namespace slosh::core::sph {

void MirroredGhosts::build(const SimParams& p, const Particles& fluid, WallGhosts& ghosts,
                           double band) {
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
  for (int i = 0; i < p.particles; ++i) {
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
  const int n = p.particles, total = n + s.ghosts.count;
  const bool hydrostatic = p.numerics.hydrostatic_ghosts;
  const double fx = -a_g.x, fy = -(kGravity + a_g.y);  // m/s^2, the tank frame's body force
  for (int a = 0; a < total; ++a) {
    const int k = nl.order[a];
    if (k < n) {
      nl.mat[4 * a + 2] = fluid.p[k] / (fluid.rho[k] * fluid.rho[k]);
      continue;
    }
    const int g = k - n, src = s.ghosts.source[g];
    double pg = fluid.p[src];
    if (hydrostatic)
      pg += fluid.rho[src] *
            (fx * (nl.kin[4 * a] - fluid.x[src]) + fy * (nl.kin[4 * a + 1] - fluid.y[src]));
    nl.mat[4 * a + 2] = pg / (fluid.rho[src] * fluid.rho[src]);
  }
}

}  // namespace slosh::core::sph
