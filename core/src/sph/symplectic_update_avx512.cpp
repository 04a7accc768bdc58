// The symplectic particle updates for AVX-512 (compiled with -mavx512f -mavx512dq -mavx512vl
// and -ffp-contract=off, so without FMA): eight particles per vector.
#define SLOSH_ISA_NS avx512
#define SLOSH_SYMPLECTIC_WIDTH 8
#include "sph/symplectic_update.inc"
