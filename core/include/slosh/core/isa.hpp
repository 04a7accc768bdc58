#pragma once
// The instruction sets the SPH pair loop is built for, chosen at run time. Every path does the
// same IEEE operations in the same order, so a run gives bit-identical results on each.

namespace slosh::core {

enum class Isa {
  kBaseline,  // x86-64 baseline (SSE2): two doubles per instruction
  kAvx2,      // AVX2: four doubles per instruction
  kAvx512,    // AVX-512 (F, DQ, VL): eight doubles per instruction
};

/// Whether this machine runs `isa`.
bool isa_supported(Isa isa);
/// The instruction set the pair loop uses: the widest supported, unless set_isa() chose one
/// (or the environment variable SLOSH_ISA=baseline|avx2 at the first call: that one, if the
/// machine has it).
Isa current_isa();
/// Chooses the instruction set for all runs of the process (tests and benchmarks); an
/// unsupported one is ignored. Returns the one in use afterwards.
Isa set_isa(Isa isa);
const char* to_string(Isa isa);

}  // namespace slosh::core
