#pragma once
// The core's clock, for the benches that turn cycles into time (bench_paper, bench_pipes).

#include <algorithm>
#include <chrono>
#include <vector>

namespace slosh::bench {

// The core's clock, GHz: a chain of 2e8 dependent one-cycle integer additions (the loop's
// counter runs beside it), timed; median of five. The pipes' floors of docs/performance.md are
// in cycles, and this turns them into time on the machine of the run.
inline double core_clock_ghz() {
  constexpr long kAdds = 200000000;
  std::vector<double> ghz;
  for (int round = 0; round < 5; ++round) {
    long x = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < kAdds; ++i) {
#if defined(__x86_64__)
      asm volatile("add $1, %0" : "+r"(x));
#else
      asm volatile("" : "+r"(x));
      ++x;
#endif
    }
    const auto t1 = std::chrono::steady_clock::now();
    ghz.push_back(double(kAdds) / std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  std::sort(ghz.begin(), ghz.end());
  return ghz[2];
}

}  // namespace slosh::bench
