// The neighbour structure of the SPH engine: ghosts (from the wall treatment), the cell-linked
// list, the gather into cell order and the gather-only Verlet list (Verlet 1967).

#include <algorithm>

#include "sph/internal.hpp"
#include "sph/walls.hpp"

namespace slosh::core {
namespace sph {

int ghost_capacity(const SimParams& p, double band) {
  const bool roomy = p.tank.length >= 2.0 * band && p.tank.height >= 2.0 * band;
  return (roomy ? 3 : 8) * p.particles;
}

void gather(const SimParams& p, SimState& s) {
  const Particles& fluid = s.particles;
  const WallGhosts& ghosts = s.ghosts;
  NeighbourLists& nl = s.neighbours;
  const int n = p.particles, total = n + ghosts.count;
  double* __restrict kin = nl.kin.data();
  double* __restrict mat = nl.mat.data();
  for (int a = 0; a < total; ++a) {
    const int k = nl.order[a];
    double* q = kin + 4 * a;
    double* m = mat + 4 * a;
    if (k < n) {
      q[0] = fluid.x[k];
      q[1] = fluid.y[k];
      q[2] = fluid.u[k];
      q[3] = fluid.v[k];
      m[0] = fluid.rho[k];
      m[1] = 1.0 / fluid.rho[k];
    } else {
      const int g = k - n, src = ghosts.source[g];
      const double mx = ghosts.sign_x[g], my = ghosts.sign_y[g];
      q[0] = ghosts.offset_x[g] + mx * fluid.x[src];
      q[1] = ghosts.offset_y[g] + my * fluid.y[src];
      q[2] = mx * fluid.u[src];
      q[3] = my * fluid.v[src];
      m[0] = fluid.rho[src];
      m[1] = 1.0 / fluid.rho[src];
    }
  }
}

void rebuild(const SimParams& p, SimState& s) {
  const Particles& fluid = s.particles;
  const WallGhosts& ghosts = s.ghosts;
  NeighbourLists& nl = s.neighbours;
  const double reach = p.h + nl.skin;
  MirroredGhosts::build(p, fluid, s.ghosts, reach);
  const int n = p.particles, total = n + ghosts.count, cells = nl.ncx * nl.ncy;
  const double inv = 1.0 / nl.cell_size;
  auto cell_index = [&](double x, double y) {
    const int cx = std::clamp(static_cast<int>((x + nl.cell_size) * inv), 0, nl.ncx - 1);
    const int cy = std::clamp(static_cast<int>((y + nl.cell_size) * inv), 0, nl.ncy - 1);
    return cy * nl.ncx + cx;
  };
  std::fill(nl.cell_start.begin(), nl.cell_start.end(), 0);
  for (int k = 0; k < total; ++k) {
    double x, y;
    if (k < n) {
      x = fluid.x[k];
      y = fluid.y[k];
    } else {
      const int g = k - n, src = ghosts.source[g];
      x = ghosts.offset_x[g] + ghosts.sign_x[g] * fluid.x[src];
      y = ghosts.offset_y[g] + ghosts.sign_y[g] * fluid.y[src];
    }
    const int c = cell_index(x, y);
    nl.cell_of[k] = c;
    ++nl.cell_start[c + 1];
  }
  for (int c = 0; c < cells; ++c) nl.cell_start[c + 1] += nl.cell_start[c];
  // cell_start[c] serves as a fill cursor, then is restored by one shift
  for (int k = 0; k < total; ++k) nl.order[nl.cell_start[nl.cell_of[k]]++] = k;
  for (int c = cells; c > 0; --c) nl.cell_start[c] = nl.cell_start[c - 1];
  nl.cell_start[0] = 0;
  for (int a = 0; a < total; ++a) nl.mat[4 * a + 3] = nl.order[a] < n ? 0.0 : 1.0;
  gather(p, s);

  // full list, gather only: for each fluid particle, every particle closer than h + skin in
  // its own and the eight cells around it, in cell order, padded with the far-away slot to a
  // multiple of the SIMD lanes; ghosts have empty rows
  const double reach2 = reach * reach;
  const int* cs = nl.cell_start.data();
  const int pad = nl.pad_index;
  int count = 0;
  auto push = [&nl, &count](int b) {
    // the list outgrows its reserve only under extreme clustering; it then doubles
    if (count == static_cast<int>(nl.entries.size())) {
      nl.entries.resize(2 * count + 64);
      nl.kept_fac.resize(nl.entries.size());
      nl.kept_w.resize(nl.entries.size());
    }
    nl.entries[count++] = b;
  };
  for (int cy = 0; cy < nl.ncy; ++cy) {
    for (int cx = 0; cx < nl.ncx; ++cx) {
      const int c = cy * nl.ncx + cx;
      // the three rows of cells around c: each a contiguous range of sorted positions
      int lo[3], hi[3], ranges = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= nl.ncy) continue;
        const int row = y * nl.ncx;
        lo[ranges] = cs[row + std::max(cx - 1, 0)];
        hi[ranges] = cs[row + std::min(cx + 1, nl.ncx - 1) + 1];
        ++ranges;
      }
      for (int a = cs[c]; a < cs[c + 1]; ++a) {
        nl.row_start[a] = count;
        if (nl.mat[4 * a + 3] != 0.0) continue;
        const double xa = nl.kin[4 * a], ya = nl.kin[4 * a + 1];
        for (int r = 0; r < ranges; ++r) {
          for (int b = lo[r]; b < hi[r]; ++b) {
            const double rx = xa - nl.kin[4 * b], ry = ya - nl.kin[4 * b + 1];
            if (b != a && rx * rx + ry * ry < reach2) push(4 * b);
          }
        }
        while ((count - nl.row_start[a]) % sph::kLanes != 0) push(4 * pad);
      }
    }
  }
  nl.row_start[total] = count;
  // chunk boundaries at equal shares of the list entries
  nl.chunk_start[0] = 0;
  constexpr int chunks = NeighbourLists::kChunks;
  for (int c = 1; c < chunks; ++c) {
    const int target = static_cast<int>(static_cast<std::int64_t>(count) * c / chunks);
    nl.chunk_start[c] = static_cast<int>(
        std::lower_bound(nl.row_start.begin(), nl.row_start.begin() + total, target) -
        nl.row_start.begin());
  }
  nl.chunk_start[chunks] = total;
  for (int i = 0; i < n; ++i) {
    nl.x_build[i] = fluid.x[i];
    nl.y_build[i] = fluid.y[i];
  }
  nl.max_displacement2 = 0.0;
  nl.rebuild_needed = false;
  nl.kept_valid = false;
  ++nl.rebuilds;
}

void update_neighbours(const SimParams& p, SimState& s) {
  const NeighbourLists& nl = s.neighbours;
  if (nl.rebuild_needed || 4.0 * nl.max_displacement2 > nl.skin * nl.skin) rebuild(p, s);
  else gather(p, s);
}

}  // namespace sph

void refresh_neighbours(const SimParams& p, SimState& s) { sph::rebuild(p, s); }


std::int64_t pairs_within_support(const SimParams& p, const SimState& s) {
  const NeighbourLists& nl = s.neighbours;
  const int total = p.particles + s.ghosts.count;
  const double h2 = p.h * p.h;
  std::int64_t pairs = 0;
  for (int a = 0; a < total; ++a) {
    const double xa = nl.kin[4 * a], ya = nl.kin[4 * a + 1];
    for (int k = nl.row_start[a]; k < nl.row_start[a + 1]; ++k) {
      const double rx = xa - nl.kin[nl.entries[k]], ry = ya - nl.kin[nl.entries[k] + 1];
      pairs += rx * rx + ry * ry < h2;
    }
  }
  return pairs;
}

}  // namespace slosh::core
