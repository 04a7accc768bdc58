#pragma once
// The engine's second thread (internal to slosh_core): a helper that takes the second chunk of
// the work of a step, the particles of the chunk's rows, whose slots are contiguous
// (Particles). For AB4 that is the chunk's whole step (ab4_crank_nicolson.cpp: its records,
// its pair groups, its particles' update); for the symplectic integrator two tasks split by
// the rebuild (symplectic.cpp). Each thread so keeps its own chunk's data in its core's cache
// from step to step (docs/performance.md). The passes that run outside a step (the initial
// rates) give the helper the second chunk of the pair groups alone (rates.cpp).

#include <atomic>
#include <chrono>
#include <thread>

#include "slosh/core/sph.hpp"

namespace slosh::core {

// One turn of a spin-wait: the processor's pause hint (x86: PAUSE, which lets the sibling
// thread run and keeps the spin from flooding the memory pipeline), nothing elsewhere.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// A helper thread that runs one task at a time for the step: start() hands it a task, wait()
// returns once it is done. A step takes tens of microseconds, less than a sleep and
// wake-up, so both sides spin, yielding the core after a while and sleeping once idle long
// (between output samples, or after the run).
class PairWorker {
 public:
  PairWorker() : thread_([this] { loop(); }) {}
  ~PairWorker() {
    stop_.store(true, std::memory_order_release);
    epoch_.fetch_add(1, std::memory_order_release);
    thread_.join();
  }
  PairWorker(const PairWorker&) = delete;
  PairWorker& operator=(const PairWorker&) = delete;

  // Runs fn(context) on the helper thread; no allocation.
  void start(void (*fn)(void*), void* context) {
    fn_ = fn;
    context_ = context;
    epoch_.fetch_add(1, std::memory_order_release);
  }
  void wait() const {
    const unsigned target = epoch_.load(std::memory_order_relaxed);
    for (unsigned spin = 0; done_.load(std::memory_order_acquire) != target; ++spin) pause(spin);
  }

 private:
  // Spins (the tasks of one step follow each other closely, and the calling thread's own work
  // between two steps, a rebuild or an output sample, takes tens of microseconds), then yields
  // the core, then sleeps once idle long (after the run). A yield is a system call, which costs
  // microseconds on a virtual machine, so the spin lasts 2^15 paused turns (about a
  // millisecond) first: yielding after 2000 bare turns (a few microseconds) spent 16 % of the
  // full paper case on two threads in yields and the kernel (perf), and was 3 % slower.
  static void pause(unsigned spin) {
    if (spin > (1u << 22)) std::this_thread::sleep_for(std::chrono::microseconds(50));
    else if (spin > (1u << 15)) std::this_thread::yield();
    else cpu_relax();
  }
  void loop() {
    unsigned seen = 0;
    for (;;) {
      for (unsigned spin = 0; epoch_.load(std::memory_order_acquire) == seen; ++spin) pause(spin);
      seen = epoch_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_acquire)) return;
      fn_(context_);
      done_.store(seen, std::memory_order_release);
    }
  }

  void (*fn_)(void*) = nullptr;
  void* context_ = nullptr;
  std::atomic<unsigned> epoch_{0};
  std::atomic<unsigned> done_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: starts after the members it reads are initialised
};

}  // namespace slosh::core
