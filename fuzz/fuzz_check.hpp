#pragma once
// Checks inside the fuzz targets. A failed check prints the condition and where, then aborts:
// libFuzzer reports that as a crash and keeps the input; the replay tests (replay_main.cpp)
// fail. Unlike assert() it stays active in release builds, where the replay tests run.

#include <cstdio>
#include <cstdlib>

#define SLOSH_FUZZ_CHECK(cond, what)                                                        \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s (%s)\n", __FILE__, __LINE__, #cond, \
                   what);                                                                   \
      std::abort();                                                                         \
    }                                                                                       \
  } while (false)
