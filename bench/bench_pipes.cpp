// bench_pipes: what the floating-point pipes of this machine's cores take per cycle on AVX-512
// (zmm) registers: additions, multiplications, the records' shuffles (vpermt2pd, vunpcklpd,
// vshuff64x2, and vinsertf64x4 from memory), mixed with them, and the cycles a square root and
// a division hold the divider. The pipes' floors of the pair loop (docs/performance.md,
// scripts/pair_loop_floor.py) rest on these.
//
//   bench_pipes
//
// Each figure times 12 independent chains (zmm0-zmm11, enough to cover each instruction's
// latency) of the instruction or the mix, in assembly so that nothing else runs in the loop (no
// memory operand but vinsertf64x4's, no spill), for 4e8 instructions, on the core clock
// measured as bench_paper does (a chain of dependent integer additions); median of three. Exits 77 where the machine
// has no AVX-512.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "core_clock.hpp"
#include "slosh/core/isa.hpp"

namespace {

using slosh::bench::core_clock_ghz;

// One instruction on each of the twelve chains; zmm12 holds the index vector of vpermt2pd,
// zmm13 a factor just below one, zmm14 a tiny addend (no value overflows or turns subnormal).
#define SLOSH_ON_12(INSN)                                                                   \
  INSN(0) INSN(1) INSN(2) INSN(3) INSN(4) INSN(5) INSN(6) INSN(7) INSN(8) INSN(9) INSN(10) \
  INSN(11)
#define SLOSH_ADD(r) "vaddpd %%zmm14, %%zmm" #r ", %%zmm" #r "\n\t"
#define SLOSH_MUL(r) "vmulpd %%zmm13, %%zmm" #r ", %%zmm" #r "\n\t"
#define SLOSH_PERM(r) "vpermt2pd %%zmm13, %%zmm12, %%zmm" #r "\n\t"
#define SLOSH_UNPCK(r) "vunpcklpd %%zmm13, %%zmm" #r ", %%zmm" #r "\n\t"
#define SLOSH_SHUF(r) "vshuff64x2 $0x44, %%zmm13, %%zmm" #r ", %%zmm" #r "\n\t"
#define SLOSH_INSERT_M(r) "vinsertf64x4 $1, %[rec], %%zmm" #r ", %%zmm" #r "\n\t"
#define SLOSH_SQRT(r) "vsqrtpd %%zmm" #r ", %%zmm" #r "\n\t"
#define SLOSH_DIV(r) "vdivpd %%zmm13, %%zmm" #r ", %%zmm" #r "\n\t"
#define SLOSH_LOOP(BODY)                                                                       \
  [](long steps) {                                                                           \
    asm volatile(                                                                            \
        "vbroadcastsd %[one], %%zmm13\n\t"                                                   \
        "vbroadcastsd %[tiny], %%zmm14\n\t"                                                  \
        "vpxorq %%zmm12, %%zmm12, %%zmm12\n\t" SLOSH_ON_12(SLOSH_SET) "1:\n\t" BODY         \
        "dec %[n]\n\t"                                                                       \
        "jnz 1b\n\t"                                                                         \
        : [n] "+r"(steps)                                                                    \
        : [one] "m"(kOne), [tiny] "m"(kTiny), [rec] "m"(kRecord)                             \
        : "zmm0", "zmm1", "zmm2", "zmm3", "zmm4", "zmm5", "zmm6", "zmm7", "zmm8", "zmm9",    \
          "zmm10", "zmm11", "zmm12", "zmm13", "zmm14", "cc");                                \
  }
#define SLOSH_SET(r) "vmovapd %%zmm13, %%zmm" #r "\n\t"

constexpr double kOne = 0.9999999, kTiny = 1e-300;
// the record that vinsertf64x4 inserts from memory, as the pair loop's gathers do
alignas(32) constexpr double kRecord[4] = {0.5, 0.25, 0.125, 0.0625};

// Instructions a nanosecond of a loop that runs `per_step` instructions a step, median of three.
template <class Loop>
double per_ns(Loop loop, int per_step, long steps) {
  std::vector<double> rates;
  for (int round = 0; round < 3; ++round) {
    const auto t0 = std::chrono::steady_clock::now();
    loop(steps);
    const auto t1 = std::chrono::steady_clock::now();
    rates.push_back(double(per_step) * double(steps) /
                    std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  std::sort(rates.begin(), rates.end());
  return rates[1];
}

}  // namespace

int main() {
  if (!slosh::core::isa_supported(slosh::core::Isa::kAvx512)) {
    std::printf("bench_pipes: this machine has no AVX-512\n");
    return 77;
  }
  const double ghz = core_clock_ghz();
  std::printf("# core clock: %.2f GHz (a chain of dependent additions)\n", ghz);
  const long n = 400000000 / 12;
  struct Row {
    const char* name;
    double per_cycle;
  };
  const Row rows[] = {
      {"vaddpd", per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_ADD)), 12, n) / ghz},
      {"vmulpd", per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_MUL)), 12, n) / ghz},
      {"vpermt2pd", per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_PERM)), 12, n) / ghz},
      {"vaddpd + vmulpd",
       per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_ADD) SLOSH_ON_12(SLOSH_MUL)), 24, n / 2) / ghz},
      {"vpermt2pd + vaddpd",
       per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_PERM) SLOSH_ON_12(SLOSH_ADD)), 24, n / 2) / ghz},
      {"vpermt2pd + vmulpd",
       per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_PERM) SLOSH_ON_12(SLOSH_MUL)), 24, n / 2) / ghz},
      {"vpermt2pd + vaddpd + vmulpd",
       per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_PERM) SLOSH_ON_12(SLOSH_ADD) SLOSH_ON_12(SLOSH_MUL)),
              36, n / 3) / ghz},
      {"vunpcklpd", per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_UNPCK)), 12, n) / ghz},
      {"vunpcklpd + vaddpd + vmulpd",
       per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_UNPCK) SLOSH_ON_12(SLOSH_ADD) SLOSH_ON_12(SLOSH_MUL)),
              36, n / 3) / ghz},
      {"vshuff64x2", per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_SHUF)), 12, n) / ghz},
      {"vshuff64x2 + vaddpd + vmulpd",
       per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_SHUF) SLOSH_ON_12(SLOSH_ADD) SLOSH_ON_12(SLOSH_MUL)),
              36, n / 3) / ghz},
      {"vinsertf64x4 (memory)", per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_INSERT_M)), 12, n) / ghz},
      {"vinsertf64x4 (memory) + vaddpd + vmulpd",
       per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_INSERT_M) SLOSH_ON_12(SLOSH_ADD)
                             SLOSH_ON_12(SLOSH_MUL)),
              36, n / 3) / ghz},
  };
  for (const Row& r : rows) std::printf("%-40s %.2f a cycle\n", r.name, r.per_cycle);
  const double sqrt_cycles = ghz / per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_SQRT)), 12, n / 16);
  const double div_cycles = ghz / per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_DIV)), 12, n / 16);
  const double pair_cycles =
      2.0 * ghz / per_ns(SLOSH_LOOP(SLOSH_ON_12(SLOSH_SQRT) SLOSH_ON_12(SLOSH_DIV)), 24, n / 32);
  std::printf("%-40s %.1f cycles each\n", "vsqrtpd", sqrt_cycles);
  std::printf("%-40s %.1f cycles each\n", "vdivpd", div_cycles);
  std::printf("%-40s %.1f cycles a pair\n", "vsqrtpd + vdivpd", pair_cycles);
  return 0;
}
