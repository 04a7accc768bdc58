// The fluid slots' records on AVX-512 (compiled with -mavx512f -mavx512dq -mavx512vl): eight
// slots at a time, their fields transposed into eight records of four and written with masked
// stores of the fields asked; the last slots of the range slot by slot, as on the baseline.
#include <immintrin.h>

#include <cstring>

#include "sph/records.hpp"

namespace slosh::core::sph::avx512 {

namespace {

typedef double v8 __attribute__((vector_size(64)));
typedef double v4 __attribute__((vector_size(32)));

inline v8 load(const double* p) {
  v8 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}

// The four fields f0..f3 of eight slots as eight records of four, each stored under `mask`
// (bit j: field j) at base + 4 position[l] for lane l: one round of in-lane unpacks, one of
// two-input permutes.
inline void store_records(v8 f0, v8 f1, v8 f2, v8 f3, double* base, const int* position,
                          __mmask8 mask) {
  const v8 a = __builtin_shufflevector(f0, f1, 0, 8, 2, 10, 4, 12, 6, 14);  // f0 f1 of 0 2 4 6
  const v8 b = __builtin_shufflevector(f0, f1, 1, 9, 3, 11, 5, 13, 7, 15);  // of 1 3 5 7
  const v8 c = __builtin_shufflevector(f2, f3, 0, 8, 2, 10, 4, 12, 6, 14);
  const v8 d = __builtin_shufflevector(f2, f3, 1, 9, 3, 11, 5, 13, 7, 15);
  const v8 r02 = __builtin_shufflevector(a, c, 0, 1, 8, 9, 2, 3, 10, 11);  // records of 0 | 2
  const v8 r46 = __builtin_shufflevector(a, c, 4, 5, 12, 13, 6, 7, 14, 15);
  const v8 r13 = __builtin_shufflevector(b, d, 0, 1, 8, 9, 2, 3, 10, 11);
  const v8 r57 = __builtin_shufflevector(b, d, 4, 5, 12, 13, 6, 7, 14, 15);
  auto put = [&](int lane, v8 pair, bool upper) {
    const v4 r = upper ? __builtin_shufflevector(pair, pair, 4, 5, 6, 7)
                       : __builtin_shufflevector(pair, pair, 0, 1, 2, 3);
    _mm256_mask_storeu_pd(base + 4 * position[lane], mask, __m256d(r));
  };
  put(0, r02, false);
  put(1, r13, false);
  put(2, r02, true);
  put(3, r13, true);
  put(4, r46, false);
  put(5, r57, false);
  put(6, r46, true);
  put(7, r57, true);
}

}  // namespace

void write_slot_records(const SlotRecords& w, int first, int last) {
  const __mmask8 kin_mask = __mmask8((w.positions ? 0x3 : 0) | (w.velocities ? 0xc : 0));
  const __mmask8 mat_mask = __mmask8(w.densities ? (w.pressure ? 0x7 : 0x3) : 0);
  int k = first;
  for (; k + 8 <= last; k += 8) {
    if (kin_mask)
      store_records(load(w.x + k), load(w.y + k), load(w.u + k), load(w.v + k), w.kin,
                    w.position + k, kin_mask);
    if (mat_mask) {
      const v8 rho = load(w.rho + k);
      const v8 inv = 1.0 / rho;
      std::memcpy(w.inv_rho + k, &inv, sizeof inv);
      v8 prr = {};
      if (w.pressure) {
        prr = load(w.p + k) / (rho * rho);
        std::memcpy(w.p_rho2 + k, &prr, sizeof prr);
      }
      store_records(rho, inv, prr, v8{}, w.mat, w.position + k, mat_mask);
    }
  }
  baseline::write_slot_records(w, k, last);
}

}  // namespace slosh::core::sph::avx512
