#pragma once
// The core's clock, for the benches that turn cycles into time (bench_paper, bench_pipes).

#include <algorithm>
#include <chrono>
#include <vector>

namespace slosh::bench {

// The core's clock, GHz, from one round: a chain of `adds` dependent one-cycle integer additions
// (the loop's counter runs beside it), timed.
inline double core_clock_round_ghz(long adds) {
  long x = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < adds; ++i) {
#if defined(__x86_64__)
    asm volatile("add $1, %0" : "+r"(x));
#else
    asm volatile("" : "+r"(x));
    ++x;
#endif
  }
  const auto t1 = std::chrono::steady_clock::now();
  return double(adds) / std::chrono::duration<double, std::nano>(t1 - t0).count();
}

// The core's clock, GHz: the median of five rounds of 2e8 additions. The pipes' floors of
// docs/performance.md are in cycles, and this turns them into time on the machine of the run.
inline double core_clock_ghz() {
  std::vector<double> ghz;
  for (int round = 0; round < 5; ++round) ghz.push_back(core_clock_round_ghz(200000000));
  std::sort(ghz.begin(), ghz.end());
  return ghz[2];
}

}  // namespace slosh::bench
