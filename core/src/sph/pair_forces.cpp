// The pair loop for the x86-64 baseline, and the run-time choice of the instruction set.
#define SLOSH_ISA_NS baseline
#include "sph/pair_forces.inc"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace slosh::core {
namespace {

Isa best_isa() {
  const char* forced = std::getenv("SLOSH_ISA");
  if (forced && std::strcmp(forced, "baseline") == 0) return Isa::kBaseline;
  return isa_supported(Isa::kAvx2) ? Isa::kAvx2 : Isa::kBaseline;
}

std::atomic<Isa>& chosen() {
  static std::atomic<Isa> isa{best_isa()};
  return isa;
}

}  // namespace

bool isa_supported(Isa isa) {
  switch (isa) {
    case Isa::kBaseline: return true;
    case Isa::kAvx2:
#if defined(SLOSH_HAVE_AVX2)
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

Isa current_isa() { return chosen().load(std::memory_order_relaxed); }

Isa set_isa(Isa isa) {
  if (isa_supported(isa)) chosen().store(isa, std::memory_order_relaxed);
  return current_isa();
}

const char* to_string(Isa isa) {
  switch (isa) {
    case Isa::kBaseline: return "baseline";
    case Isa::kAvx2: return "avx2";
  }
  return "?";
}

namespace sph {

double pair_rows(const PairJob& job, Pass pass, int row_begin, int row_end) {
#if defined(SLOSH_HAVE_AVX2)
  if (current_isa() == Isa::kAvx2) return avx2::pair_rows(job, pass, row_begin, row_end);
#endif
  return baseline::pair_rows(job, pass, row_begin, row_end);
}

}  // namespace sph
}  // namespace slosh::core
