// The wall-pressure meter's profile loop for AVX2 (-mavx2 -mno-fma -ffp-contract=off).
#define SLOSH_ISA_NS avx2
#include "wall_profile.inc"
