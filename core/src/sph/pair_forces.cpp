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
  if (forced && std::strcmp(forced, "avx2") == 0 && isa_supported(Isa::kAvx2)) return Isa::kAvx2;
  if (isa_supported(Isa::kAvx512)) return Isa::kAvx512;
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
    case Isa::kAvx512:
#if defined(SLOSH_HAVE_AVX512)
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl");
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
    case Isa::kAvx512: return "avx512";
  }
  return "?";
}

namespace sph {

double pair_groups(const PairJob& job, Pass pass, int group_begin, int group_end) {
  switch (current_isa()) {
#if defined(SLOSH_HAVE_AVX512)
    case Isa::kAvx512: return avx512::pair_groups(job, pass, group_begin, group_end);
#endif
#if defined(SLOSH_HAVE_AVX2)
    case Isa::kAvx2: return avx2::pair_groups(job, pass, group_begin, group_end);
#endif
    default: return baseline::pair_groups(job, pass, group_begin, group_end);
  }
}

int list_candidates(const double* sx, const double* sy, int lo, int hi, int self, double x,
                    double y, double reach2, int* out) {
  switch (current_isa()) {
#if defined(SLOSH_HAVE_AVX512)
    case Isa::kAvx512: return avx512::list_candidates(sx, sy, lo, hi, self, x, y, reach2, out);
#endif
#if defined(SLOSH_HAVE_AVX2)
    case Isa::kAvx2: return avx2::list_candidates(sx, sy, lo, hi, self, x, y, reach2, out);
#endif
    default: return baseline::list_candidates(sx, sy, lo, hi, self, x, y, reach2, out);
  }
}

}  // namespace sph
}  // namespace slosh::core
