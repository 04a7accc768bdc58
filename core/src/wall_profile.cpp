// The wall-pressure meter's profile loop for the x86-64 baseline, and the run-time choice of
// the instruction set (the pair loop's, slosh/core/isa.hpp).
#define SLOSH_ISA_NS baseline
#include "wall_profile.inc"

#include "slosh/core/isa.hpp"

namespace slosh::core::wall {

ProfileFn profile_for_current_isa() {
  switch (current_isa()) {
#if defined(SLOSH_HAVE_AVX512)
    case Isa::kAvx512: return avx512::profile;
#endif
#if defined(SLOSH_HAVE_AVX2)
    case Isa::kAvx2: return avx2::profile;
#endif
    default: return baseline::profile;
  }
}

}  // namespace slosh::core::wall
