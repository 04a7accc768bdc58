// The AB4 particle update for AVX2 (compiled with -mavx2, without FMA): four particles per
// vector.
#define SLOSH_ISA_NS avx2
#define SLOSH_AB4_WIDTH 4
#include "sph/ab4_update.inc"
