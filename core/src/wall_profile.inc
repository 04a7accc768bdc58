// The profile loop of wall_profile.hpp, compiled once per instruction set: wall_profile.cpp
// includes this file for the x86-64 baseline, wall_profile_avx2.cpp with -mavx2 and
// wall_profile_avx512.cpp with -mavx512f; SLOSH_ISA_NS names the namespace. Eight images at a
// time in eight partial sums (one vector of eight doubles, two of four, four of two), the
// remainder into the first lanes in turn.

#include <algorithm>
#include <cmath>

#include "wall_profile.hpp"

namespace slosh::core::wall::SLOSH_ISA_NS {

void profile(const BinnedImages& im, int cells, double ds, const WendlandC2Kernel& kernel,
             double wet, double* pressure) {
  const double* __restrict is = im.s;
  const double* __restrict id2 = im.d2;
  const double* __restrict iv = im.volume;
  const double* __restrict ic0 = im.c0;
  const double* __restrict ic1 = im.c1;
  const int m = im.reach_cells;
  for (int k = 0; k < cells; ++k) {
    const double s = (k + 0.5) * ds;
    const int first = im.bin_start[k + 1];
    const int last = im.bin_start[std::min(k + 2 * m + 2, im.bins)];
    double pn[8] = {}, pd[8] = {};
    auto add = [&](int i, int l) {
      const double off = s - is[i];
      const double w = iv[i] * kernel.w_within(std::sqrt(id2[i] + off * off));
      pn[l] += w * (ic0[i] + ic1[i] * s);
      pd[l] += w;
    };
    int i = first;
    for (; i + 8 <= last; i += 8)
      for (int l = 0; l < 8; ++l) add(i + l, l);
    for (int l = 0; i < last; ++i, ++l) add(i, l);
    const double num = ((pn[0] + pn[1]) + (pn[2] + pn[3])) + ((pn[4] + pn[5]) + (pn[6] + pn[7]));
    const double den = ((pd[0] + pd[1]) + (pd[2] + pd[3])) + ((pd[4] + pd[5]) + (pd[6] + pd[7]));
    pressure[k] = den >= wet ? num / den : 0.0;
  }
}

}  // namespace slosh::core::wall::SLOSH_ISA_NS
