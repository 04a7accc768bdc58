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
  const int n = p.particles, total = n + s.ghosts;
  double* __restrict kin = s.kin.data();
  double* __restrict mat = s.mat.data();
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    double* q = kin + 4 * a;
    double* m = mat + 4 * a;
    if (k < n) {
      q[0] = s.x[k];
      q[1] = s.y[k];
      q[2] = s.u[k];
      q[3] = s.v[k];
      m[0] = s.rho[k];
      m[1] = 1.0 / s.rho[k];
    } else {
      const int g = k - n, src = s.ghost_source[g];
      const double mx = s.ghost_sign_x[g], my = s.ghost_sign_y[g];
      q[0] = s.ghost_offset_x[g] + mx * s.x[src];
      q[1] = s.ghost_offset_y[g] + my * s.y[src];
      q[2] = mx * s.u[src];
      q[3] = my * s.v[src];
      m[0] = s.rho[src];
      m[1] = 1.0 / s.rho[src];
    }
  }
}

void rebuild(const SimParams& p, SimState& s) {
  const double reach = p.h + s.skin;
  MirroredGhosts::build(p, s, reach);
  const int n = p.particles, total = n + s.ghosts, cells = s.ncx * s.ncy;
  const double inv = 1.0 / s.cell_size;
  auto cell_index = [&](double x, double y) {
    const int cx = std::clamp(static_cast<int>((x + s.cell_size) * inv), 0, s.ncx - 1);
    const int cy = std::clamp(static_cast<int>((y + s.cell_size) * inv), 0, s.ncy - 1);
    return cy * s.ncx + cx;
  };
  std::fill(s.cell_start.begin(), s.cell_start.end(), 0);
  for (int k = 0; k < total; ++k) {
    double x, y;
    if (k < n) {
      x = s.x[k];
      y = s.y[k];
    } else {
      const int g = k - n, src = s.ghost_source[g];
      x = s.ghost_offset_x[g] + s.ghost_sign_x[g] * s.x[src];
      y = s.ghost_offset_y[g] + s.ghost_sign_y[g] * s.y[src];
    }
    const int c = cell_index(x, y);
    s.cell_of[k] = c;
    ++s.cell_start[c + 1];
  }
  for (int c = 0; c < cells; ++c) s.cell_start[c + 1] += s.cell_start[c];
  // cell_start[c] serves as a fill cursor, then is restored by one shift
  for (int k = 0; k < total; ++k) s.order[s.cell_start[s.cell_of[k]]++] = k;
  for (int c = cells; c > 0; --c) s.cell_start[c] = s.cell_start[c - 1];
  s.cell_start[0] = 0;
  for (int a = 0; a < total; ++a) s.mat[4 * a + 3] = s.order[a] < n ? 0.0 : 1.0;
  gather(p, s);

  // full list, gather only: for each fluid particle, every particle closer than h + skin in
  // its own and the eight cells around it, in cell order, padded with the far-away slot to a
  // multiple of the SIMD lanes; ghosts have empty rows
  const double reach2 = reach * reach;
  const int* cs = s.cell_start.data();
  const int pad = s.pad_index;
  int count = 0;
  auto push = [&s, &count](int b) {
    // the list outgrows its reserve only under extreme clustering; it then doubles
    if (count == static_cast<int>(s.neighbours.size())) {
      s.neighbours.resize(2 * count + 64);
      s.pair_fac.resize(s.neighbours.size());
      s.pair_w.resize(s.neighbours.size());
    }
    s.neighbours[count++] = b;
  };
  for (int cy = 0; cy < s.ncy; ++cy) {
    for (int cx = 0; cx < s.ncx; ++cx) {
      const int c = cy * s.ncx + cx;
      // the three rows of cells around c: each a contiguous range of sorted positions
      int lo[3], hi[3], ranges = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= s.ncy) continue;
        const int row = y * s.ncx;
        lo[ranges] = cs[row + std::max(cx - 1, 0)];
        hi[ranges] = cs[row + std::min(cx + 1, s.ncx - 1) + 1];
        ++ranges;
      }
      for (int a = cs[c]; a < cs[c + 1]; ++a) {
        s.neighbour_start[a] = count;
        if (s.mat[4 * a + 3] != 0.0) continue;
        const double xa = s.kin[4 * a], ya = s.kin[4 * a + 1];
        for (int r = 0; r < ranges; ++r) {
          for (int b = lo[r]; b < hi[r]; ++b) {
            const double rx = xa - s.kin[4 * b], ry = ya - s.kin[4 * b + 1];
            if (b != a && rx * rx + ry * ry < reach2) push(4 * b);
          }
        }
        while ((count - s.neighbour_start[a]) % sph::kLanes != 0) push(4 * pad);
      }
    }
  }
  s.neighbour_start[total] = count;
  // chunk boundaries at equal shares of the list entries
  s.chunk_start[0] = 0;
  for (int c = 1; c < SimState::kChunks; ++c) {
    const int target = static_cast<int>(static_cast<std::int64_t>(count) * c / SimState::kChunks);
    s.chunk_start[c] = static_cast<int>(
        std::lower_bound(s.neighbour_start.begin(), s.neighbour_start.begin() + total, target) -
        s.neighbour_start.begin());
  }
  s.chunk_start[SimState::kChunks] = total;
  for (int i = 0; i < n; ++i) {
    s.x_build[i] = s.x[i];
    s.y_build[i] = s.y[i];
  }
  s.max_displacement2 = 0.0;
  s.rebuild_needed = false;
  s.pair_cache_valid = false;
  ++s.rebuilds;
}

void update_neighbours(const SimParams& p, SimState& s) {
  if (s.rebuild_needed || 4.0 * s.max_displacement2 > s.skin * s.skin) rebuild(p, s);
  else gather(p, s);
}

}  // namespace sph

void refresh_neighbours(const SimParams& p, SimState& s) { sph::rebuild(p, s); }


std::int64_t pairs_within_support(const SimParams& p, const SimState& s) {
  const int total = p.particles + s.ghosts;
  const double h2 = p.h * p.h;
  std::int64_t pairs = 0;
  for (int a = 0; a < total; ++a) {
    const double xa = s.kin[4 * a], ya = s.kin[4 * a + 1];
    for (int k = s.neighbour_start[a]; k < s.neighbour_start[a + 1]; ++k) {
      const double rx = xa - s.kin[s.neighbours[k]], ry = ya - s.kin[s.neighbours[k] + 1];
      pairs += rx * rx + ry * ry < h2;
    }
  }
  return pairs;
}

}  // namespace slosh::core
