// The symplectic particle updates for AVX2 (compiled with -mavx2, without FMA): four particles
// per vector.
#define SLOSH_ISA_NS avx2
#define SLOSH_SYMPLECTIC_WIDTH 4
#include "sph/symplectic_update.inc"
