// The fluid slots' share of a gather (core/src/sph/records.hpp): every path writes 1/rho,
// p/rho^2 and the records' fields asked, at each slot's sorted position, and leaves every other
// value as it was; AVX-512 the same bits as the slot-by-slot baseline.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "slosh/core/isa.hpp"
#include "sph/records.hpp"

namespace slosh::core {
namespace {

constexpr int kSlots = 45, kPositions = 70;  // records beyond the slots' (ghosts, padding)
constexpr double kUntouched = -7.25;         // what the outputs hold before a write

struct Scene {
  std::vector<double> x, y, u, v, rho, p, inv, prr, kin, mat;
  std::vector<int> position;
};

Scene scene() {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scene s;
  for (int k = 0; k < kSlots; ++k) {
    s.x.push_back(unit(gen));
    s.y.push_back(unit(gen));
    s.u.push_back(unit(gen) - 0.5);
    s.v.push_back(unit(gen) - 0.5);
    s.rho.push_back(990.0 + 20.0 * unit(gen));
    s.p.push_back(1e3 * (unit(gen) - 0.2));
  }
  // increasing sorted positions with gaps, as the rows' among the ghosts
  for (int k = 0, pos = 0; k < kSlots; ++k, pos += 1 + int(gen() % 2)) s.position.push_back(pos);
  s.inv.assign(kSlots, kUntouched);
  s.prr.assign(kSlots, kUntouched);
  s.kin.assign(4 * kPositions, kUntouched);
  s.mat.assign(4 * kPositions, kUntouched);
  return s;
}

sph::SlotRecords of(Scene& s, int fields, bool pressure) {
  sph::SlotRecords w{s.x.data(),   s.y.data(),   s.u.data(),        s.v.data(),
                     s.rho.data(), s.p.data(),   s.position.data(), s.inv.data(),
                     s.prr.data(), s.kin.data(), s.mat.data()};
  w.positions = fields & 1;
  w.velocities = fields & 2;
  w.densities = fields & 4;
  w.pressure = pressure;
  return w;
}

// What slots [first, last) must hold after a write, and the rest untouched.
void expect_written(const Scene& s, int fields, bool pressure, int first, int last) {
  std::vector<double> kin(4 * kPositions, kUntouched), mat(4 * kPositions, kUntouched);
  std::vector<double> inv(kSlots, kUntouched), prr(kSlots, kUntouched);
  for (int k = first; k < last; ++k) {
    const int q = 4 * s.position[k];
    if (fields & 1) kin[q] = s.x[k], kin[q + 1] = s.y[k];
    if (fields & 2) kin[q + 2] = s.u[k], kin[q + 3] = s.v[k];
    if (fields & 4) {
      inv[k] = 1.0 / s.rho[k];
      mat[q] = s.rho[k];
      mat[q + 1] = inv[k];
      if (pressure) prr[k] = mat[q + 2] = s.p[k] / (s.rho[k] * s.rho[k]);
    }
  }
  EXPECT_EQ(s.kin, kin);
  EXPECT_EQ(s.mat, mat);
  EXPECT_EQ(s.inv, inv);
  EXPECT_EQ(s.prr, prr);
}

TEST(SlotRecords, EveryPathWritesTheFieldsAskedAndLeavesTheRest) {
  const int ranges[][2] = {{0, kSlots}, {3, 37}, {8, 16}, {5, 9}, {20, 20}};
  for (int fields = 1; fields < 8; ++fields)
    for (bool pressure : {false, true}) {
      if (pressure && !(fields & 4)) continue;
      for (const auto& r : ranges) {
        SCOPED_TRACE(testing::Message() << "fields " << fields << ", pressure " << pressure
                                        << ", slots " << r[0] << "-" << r[1]);
        Scene base = scene();
        sph::baseline::write_slot_records(of(base, fields, pressure), r[0], r[1]);
        expect_written(base, fields, pressure, r[0], r[1]);
#if defined(__x86_64__)
        if (isa_supported(Isa::kAvx512)) {
          Scene wide = scene();
          sph::avx512::write_slot_records(of(wide, fields, pressure), r[0], r[1]);
          // the same bits: compared as bytes, so that a sign of zero or a NaN would count
          ASSERT_EQ(0, std::memcmp(wide.kin.data(), base.kin.data(), 8 * base.kin.size()));
          ASSERT_EQ(0, std::memcmp(wide.mat.data(), base.mat.data(), 8 * base.mat.size()));
          ASSERT_EQ(0, std::memcmp(wide.inv.data(), base.inv.data(), 8 * base.inv.size()));
          ASSERT_EQ(0, std::memcmp(wide.prr.data(), base.prr.data(), 8 * base.prr.size()));
        }
#endif
      }
    }
}

}  // namespace
}  // namespace slosh::core
