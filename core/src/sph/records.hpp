#pragma once
// The fluid slots' share of a gather into the records (internal to slosh_core): each slot's
// reciprocal density and p/rho^2, and its values written to the records of its row's sorted
// position (NeighbourLists::kin and mat). A scalar loop on the x86-64 baseline and AVX2, eight
// slots at a time on AVX-512 (records_avx512.cpp), chosen at run time (slosh/core/isa.hpp):
// copies and one IEEE division each, so the same bits on every path.

namespace slosh::core::sph {

struct SlotRecords {
  const double *x, *y, *u, *v, *rho, *p;  // per slot
  const int* position;                    // per slot: its row's sorted position
  double *inv_rho, *p_rho2;               // per slot: 1/rho and p/rho^2 (written)
  double *kin, *mat;                      // the records (written at 4 position)
  bool positions = false, velocities = false, densities = false;  // the fields to write
  bool pressure = false;  // with the densities: p/rho^2 too (else the records' is kept)
};

// Slots [first, last): with densities, inv_rho and (with pressure) p_rho2 first, then each
// slot's record fields: x, y of kin with positions, u, v with velocities; rho, 1/rho and (with
// pressure) p/rho^2 of mat with densities. The records' other fields are left as they are.
void write_slot_records(const SlotRecords& w, int first, int last);

namespace baseline {
void write_slot_records(const SlotRecords& w, int first, int last);
}
namespace avx512 {
void write_slot_records(const SlotRecords& w, int first, int last);
}

}  // namespace slosh::core::sph
