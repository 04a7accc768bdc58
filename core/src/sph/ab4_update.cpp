// The AB4 particle update for the x86-64 baseline (two particles per SSE2 vector), and the
// run-time choice of the instruction set (the pair loop's, slosh/core/isa.hpp).
#define SLOSH_ISA_NS baseline
#define SLOSH_AB4_WIDTH 2
#include "sph/ab4_update.inc"

#include "slosh/core/isa.hpp"

namespace slosh::core::sph {

void ab4_slots(const Ab4Update& U, int first, int last, Ab4Reduced<double>& R) {
  switch (current_isa()) {
#if defined(SLOSH_HAVE_AVX512)
    case Isa::kAvx512: return avx512::ab4_slots(U, first, last, R);
#endif
#if defined(SLOSH_HAVE_AVX2)
    case Isa::kAvx2: return avx2::ab4_slots(U, first, last, R);
#endif
    default: return baseline::ab4_slots(U, first, last, R);
  }
}

}  // namespace slosh::core::sph
