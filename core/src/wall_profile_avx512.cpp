// The wall-pressure meter's profile loop for AVX-512 (-mavx512f -mavx512dq -mavx512vl,
// -mprefer-vector-width=512, -ffp-contract=off): the eight partial sums in one register.
#define SLOSH_ISA_NS avx512
#include "wall_profile.inc"
