// The fluid slots' records, slot by slot (the x86-64 baseline and AVX2), and the run-time
// choice of the instruction set.
#include "sph/records.hpp"

#include "slosh/core/isa.hpp"

namespace slosh::core::sph {

namespace baseline {

void write_slot_records(const SlotRecords& w, int first, int last) {
  const double* __restrict rho = w.rho;
  const double* __restrict pres = w.p;
  double* __restrict inv = w.inv_rho;
  double* __restrict prr = w.p_rho2;
  if (w.densities) {
    for (int k = first; k < last; ++k) inv[k] = 1.0 / rho[k];
    if (w.pressure)
      for (int k = first; k < last; ++k) prr[k] = pres[k] / (rho[k] * rho[k]);
  }
  for (int k = first; k < last; ++k) {
    double* q = w.kin + 4 * w.position[k];
    double* m = w.mat + 4 * w.position[k];
    if (w.positions) {
      q[0] = w.x[k];
      q[1] = w.y[k];
    }
    if (w.velocities) {
      q[2] = w.u[k];
      q[3] = w.v[k];
    }
    if (w.densities) {
      m[0] = rho[k];
      m[1] = inv[k];
      if (w.pressure) m[2] = prr[k];
    }
  }
}

}  // namespace baseline

void write_slot_records(const SlotRecords& w, int first, int last) {
#if defined(SLOSH_HAVE_AVX512)
  if (current_isa() == Isa::kAvx512) return avx512::write_slot_records(w, first, last);
#endif
  baseline::write_slot_records(w, first, last);
}

}  // namespace slosh::core::sph
