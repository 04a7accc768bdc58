// The symplectic particle updates for the x86-64 baseline (two particles per SSE2 vector), the
// run-time choice of the instruction set (the pair loop's, slosh/core/isa.hpp), and the fold of
// what they found.
#define SLOSH_ISA_NS baseline
#define SLOSH_SYMPLECTIC_WIDTH 2
#include "sph/symplectic_update.inc"

#include <algorithm>

#include "slosh/core/isa.hpp"

namespace slosh::core::sph {

void join(KdkReduced& into, const KdkReduced& r) {
  into.bounces += r.bounces;
  into.disp2 = std::max(into.disp2, r.disp2);
  into.speed2 = std::max(into.speed2, r.speed2);
  into.accel2 = std::max(into.accel2, r.accel2);
  StepCheck& c = into.check;
  const StepCheck& d = r.check;
  if (d.max_dev > c.max_dev || (d.max_dev == c.max_dev && d.worst >= 0 && (c.worst < 0 || d.worst < c.worst))) {
    c.max_dev = d.max_dev;
    c.worst = d.worst;
  }
  c.bad = std::max(c.bad, d.bad);
  if (d.outside >= 0 && (c.outside < 0 || d.outside < c.outside)) c.outside = d.outside;
}

// the update of the widest instruction set in use
#if defined(SLOSH_HAVE_AVX512) && defined(SLOSH_HAVE_AVX2)
#define SLOSH_DISPATCH(call)                                   \
  switch (current_isa()) {                                     \
    case Isa::kAvx512: return avx512::call;                    \
    case Isa::kAvx2: return avx2::call;                        \
    default: return baseline::call;                            \
  }
#else
#define SLOSH_DISPATCH(call) return baseline::call;
#endif

void half_kicks(const Kdk& K, SlotRange slots, KdkReduced& R) {
  SLOSH_DISPATCH(half_kicks(K, slots, R))
}
void drifts(const Kdk& K, SlotRange slots, KdkReduced& R) { SLOSH_DISPATCH(drifts(K, slots, R)) }
void densities(const Kdk& K, SlotRange slots) { SLOSH_DISPATCH(densities(K, slots)) }
void second_kicks(const Kdk& K, SlotRange slots, KdkReduced& R) {
  SLOSH_DISPATCH(second_kicks(K, slots, R))
}
#undef SLOSH_DISPATCH

}  // namespace slosh::core::sph
