#include "sph/walls.hpp"

#include <cassert>

#include "slosh/core/accelerogram.hpp"

namespace slosh::core::sph {

void MirroredGhosts::build(const SimParams& p, SimState& s, double band) {
  const double L = p.tank.length, H = p.tank.height;
  const bool corners = p.numerics.corner_ghosts;
  s.ghosts = 0;
  auto add = [&s](int source, double sx, double ox, double sy, double oy) {
    const int g = s.ghosts++;
    assert(g < static_cast<int>(s.ghost_source.size()));
    s.ghost_source[g] = source;
    s.ghost_sign_x[g] = sx;
    s.ghost_offset_x[g] = ox;
    s.ghost_sign_y[g] = sy;
    s.ghost_offset_y[g] = oy;
  };
  for (int i = 0; i < p.particles; ++i) {
    const double x = s.x[i], y = s.y[i];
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

void MirroredGhosts::gather_pressure(const SimParams& p, SimState& s, double a_g) {
  const int n = p.particles, total = n + s.ghosts;
  const bool hydrostatic = p.numerics.hydrostatic_ghosts;
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    if (k < n) {
      s.mat[4 * a + 2] = s.p[k] / (s.rho[k] * s.rho[k]);
      continue;
    }
    const int g = k - n, src = s.ghost_source[g];
    double pg = s.p[src];
    if (hydrostatic)
      pg += s.rho[src] *
            (-a_g * (s.kin[4 * a] - s.x[src]) - kGravity * (s.kin[4 * a + 1] - s.y[src]));
    s.mat[4 * a + 2] = pg / (s.rho[src] * s.rho[src]);
  }
}

}  // namespace slosh::core::sph
