// The pair loop for AVX-512 (compiled with -mavx512f -mavx512dq -mavx512vl and
// -ffp-contract=off, so without FMA: see pair_forces.inc): one register per vector of eight
// doubles, the records transposed across it.
#define SLOSH_ISA_NS avx512
#define SLOSH_WIDE 1
#include "sph/pair_forces.inc"
