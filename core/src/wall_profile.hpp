#pragma once
// The inner loop of the wall-pressure meter (wall_loads.cpp): the Shepard pressure at each
// profile cell of a wall from the images binned along it. Built like the pair loop for the
// x86-64 baseline, AVX2 and AVX-512 (slosh/core/isa.hpp), with the same operations in the same
// order on each (eight partial sums, no FMA), so every instruction set gives the same bits.

#include "slosh/core/kernel.hpp"

namespace slosh::core::wall {

/// The images near one wall, sorted by bin: along-wall position s (m), squared distance from
/// the wall d2 (m^2), volume m / rho (m^2) and the carried pressure c0 + c1 s (Pa, Pa/m); bin
/// b's images are [bin_start[b], bin_start[b + 1]). Cell k (midpoint (k + 1/2) ds) is bin
/// k + reach_cells + 1, so that the images within the kernel's support of it lie in the bins
/// k + 1 .. k + 2 reach_cells + 1 (reach_cells = floor(h / ds + 1/2), the cells k - reach_cells
/// .. k + reach_cells).
struct BinnedImages {
  const double *s, *d2, *volume, *c0, *c1;
  const int* bin_start;
  int bins, reach_cells;
};

/// pressure[k], k < cells: sum_i V_i W(r_ik) (c0_i + c1_i s_k) / sum_i V_i W(r_ik) over the
/// images of cell k's bins (W without its branch, WendlandC2Kernel::w_within: 0 past the
/// support), or 0 where the denominator is below `wet`. Each sum is eight partial sums, one per
/// image modulo eight, added in a fixed tree.
using ProfileFn = void (*)(const BinnedImages& images, int cells, double ds,
                           const WendlandC2Kernel& kernel, double wet, double* pressure);

/// The profile loop of the instruction set the pair loop uses (current_isa()).
ProfileFn profile_for_current_isa();

namespace baseline {
void profile(const BinnedImages& images, int cells, double ds, const WendlandC2Kernel& kernel,
             double wet, double* pressure);
}
namespace avx2 {
void profile(const BinnedImages& images, int cells, double ds, const WendlandC2Kernel& kernel,
             double wet, double* pressure);
}
namespace avx512 {
void profile(const BinnedImages& images, int cells, double ds, const WendlandC2Kernel& kernel,
             double wet, double* pressure);
}

}  // namespace slosh::core::wall
