// The pair loop for AVX2 (compiled with -mavx2, without FMA: see pair_forces.inc).
#define SLOSH_ISA_NS avx2
#include "sph/pair_forces.inc"
