// The symplectic step's particle updates (core/src/sph/symplectic_update.inc), on every
// instruction set the machine has and over split slot ranges, against the same updates written
// particle by particle: every field the same bits, and the step's checks (the largest
// deviation at its smallest slot, the largest non-finite slot, the smallest slot outside the
// tank) the same slots.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "slosh/core/isa.hpp"
#include "slosh/core/sph.hpp"
#include "sph/symplectic_update.hpp"

namespace slosh::core {
namespace {

using sph::Kdk;
using sph::KdkReduced;
using sph::SlotRange;

constexpr double kL = 0.4, kH = 0.3, kBr = 0.002;

struct Fields {
  std::vector<double> x, y, u, v, rho, pres, fu, fv, g0, g1, bounce_du, xb, yb;
  std::vector<std::uint8_t> bounced;
};

// n particles: some in the bounce band moving into the wall, one already reflected 255 times,
// two with the same largest deviation, non-finite and outside particles in the second half
Fields scene(int n) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Fields f;
  for (int i = 0; i < n; ++i) {
    f.x.push_back(kL * unit(gen));
    f.y.push_back(kH * unit(gen));
    f.u.push_back(unit(gen) - 0.5);
    f.v.push_back(unit(gen) - 0.5);
    f.rho.push_back(1000.0 * (1.0 + 0.02 * (unit(gen) - 0.5)));
    f.pres.push_back(0.0);
    f.fu.push_back(20.0 * (unit(gen) - 0.5));
    f.fv.push_back(20.0 * (unit(gen) - 0.5));
    f.g0.push_back(50.0 * (unit(gen) - 0.5));
    f.g1.push_back(50.0 * (unit(gen) - 0.5));
    f.bounce_du.push_back(-1.0);
    f.xb.push_back(f.x.back() + 1e-3 * (unit(gen) - 0.5));
    f.yb.push_back(f.y.back() + 1e-3 * (unit(gen) - 0.5));
    f.bounced.push_back(static_cast<std::uint8_t>(i % 3));
  }
  for (int i = 0; i < n; i += 5) {  // into the left wall, the right, the bottom, the top
    if (i % 4 == 0) { f.x[i] = 0.5 * kBr; f.u[i] = -0.3; }
    if (i % 4 == 1) { f.x[i] = kL - 0.5 * kBr; f.u[i] = 0.3; }
    if (i % 4 == 2) { f.y[i] = 0.5 * kBr; f.v[i] = -0.3; }
    if (i % 4 == 3) { f.y[i] = kH - 0.5 * kBr; f.v[i] = 0.3; }
  }
  f.bounced[5] = 255;  // bounces at the right wall and must stay at 255
  // the same largest deviation at slots 11 and 27 (after the density update: equal densities
  // and equal rates), 16 apart, so in the same lane of every vector width
  for (int i : {11, 27}) {
    f.rho[i] = 1060.0;
    f.g0[i] = f.g1[i] = 0.0;
  }
  f.x[21] = kL + 0.05;                                  // outside, finite
  f.y[29] = -0.05;                                      // outside, finite
  f.v[23] = std::numeric_limits<double>::quiet_NaN();   // non-finite
  f.fu[31] = std::numeric_limits<double>::infinity();   // non-finite
  return f;
}

Kdk kdk(Fields& f, double gamma) {
  const double dt = 1e-4, rho0 = 1000.0, b_tait = 2.8e4;
  return Kdk{f.x.data(),   f.y.data(),  f.u.data(),  f.v.data(),  f.rho.data(), f.pres.data(),
             f.fu.data(),  f.fv.data(), f.g0.data(), f.g1.data(), f.bounce_du.data(),
             f.bounced.data(), f.xb.data(), f.yb.data(), 0.5 * dt, dt, kL, kH, kBr, 0.5,
             1.0 / rho0, rho0, b_tait, gamma};
}

// The updates particle by particle, as the step wrote them before they were vectorised.
KdkReduced reference(const Kdk& K, int n) {
  KdkReduced R;
  for (int i = 0; i < n; ++i) {
    double un = K.u[i] + K.half * K.fu[i], vn = K.v[i] + K.half * K.fv[i];
    const double u_free = un;
    const bool bx = (K.x[i] < K.br && un < 0.0) || (K.x[i] > K.L - K.br && un > 0.0);
    const bool by = (K.y[i] < K.br && vn < 0.0) || (K.y[i] > K.H - K.br && vn > 0.0);
    if (bx) un = -K.e * un;
    if (by) vn = -K.e * vn;
    K.bounce_du[i] = un - u_free;
    R.bounces += bx || by;
    if ((bx || by) && K.bounced[i] != 255) ++K.bounced[i];
    K.u[i] = un;
    K.v[i] = vn;
  }
  for (int i = 0; i < n; ++i) {
    K.x[i] += K.dt * K.u[i];
    K.y[i] += K.dt * K.v[i];
    const double mx = K.x[i] - K.xb[i], my = K.y[i] - K.yb[i];
    R.disp2 = std::max(R.disp2, mx * mx + my * my);
  }
  for (int i = 0; i < n; ++i) {
    K.rho[i] += K.half * (K.g0[i] + K.g1[i]);
    K.pres[i] = tait_pressure(K.rho[i], K.rho0, K.b_tait, K.gamma);
  }
  for (int i = 0; i < n; ++i) {
    const double un = K.u[i] + K.half * K.fu[i], vn = K.v[i] + K.half * K.fv[i], rn = K.rho[i];
    K.u[i] = un;
    K.v[i] = vn;
    R.speed2 = std::max(R.speed2, un * un + vn * vn);
    R.accel2 = std::max(R.accel2, K.fu[i] * K.fu[i] + K.fv[i] * K.fv[i]);
    const double dev = std::abs(rn * K.inv_rho0 - 1.0);
    if (dev > R.check.max_dev) {
      R.check.max_dev = dev;
      R.check.worst = i;
    }
    const double xn = K.x[i], yn = K.y[i];
    if (!std::isfinite(xn + yn + un + vn + rn)) R.check.bad = i;
    else if (!(xn >= 0.0 && xn <= K.L && yn >= 0.0 && yn <= K.H) && R.check.outside < 0)
      R.check.outside = i;
  }
  return R;
}

void expect_same(const Fields& a, const Fields& b, const char* what) {
  // NaN compares unequal to itself: compare the bits
  auto bits = [](const std::vector<double>& v) {
    std::vector<std::uint64_t> r(v.size());
    std::memcpy(r.data(), v.data(), v.size() * sizeof(double));
    return r;
  };
  EXPECT_EQ(bits(a.x), bits(b.x)) << what;
  EXPECT_EQ(bits(a.y), bits(b.y)) << what;
  EXPECT_EQ(bits(a.u), bits(b.u)) << what;
  EXPECT_EQ(bits(a.v), bits(b.v)) << what;
  EXPECT_EQ(bits(a.rho), bits(b.rho)) << what;
  EXPECT_EQ(bits(a.pres), bits(b.pres)) << what;
  EXPECT_EQ(bits(a.bounce_du), bits(b.bounce_du)) << what;
  EXPECT_EQ(a.bounced, b.bounced) << what;
}

TEST(SymplecticUpdate, EveryInstructionSetAndSplitIsTheParticleByParticleUpdate) {
  constexpr int n = 37;  // not a multiple of any vector width: every path has a remainder
  const Isa before = current_isa();
  for (double gamma : {7.0, 1.4}) {
    Fields expected = scene(n);
    const KdkReduced want = reference(kdk(expected, gamma), n);
    // the scene holds what the checks must find
    ASSERT_GT(want.bounces, 3);
    ASSERT_EQ(expected.bounced[5], 255);
    ASSERT_EQ(want.check.worst, 11);
    ASSERT_EQ(want.check.bad, 31);
    ASSERT_EQ(want.check.outside, 21);
    for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512}) {
      if (!isa_supported(isa)) continue;
      set_isa(isa);
      for (const std::vector<SlotRange>& split :
           {std::vector<SlotRange>{{0, n}}, std::vector<SlotRange>{{0, 13}, {13, n}},
            std::vector<SlotRange>{{0, 8}, {8, 9}, {9, 27}, {27, n}}}) {
        Fields got = scene(n);
        const Kdk K = kdk(got, gamma);
        KdkReduced R;
        for (SlotRange s : split) {  // each range folds what it finds, as the chunks do
          KdkReduced r;
          sph::half_kicks(K, s, r);
          sph::join(R, r);
        }
        for (SlotRange s : split) sph::drifts(K, s, R);
        for (SlotRange s : split) sph::densities(K, s);
        for (auto it = split.rbegin(); it != split.rend(); ++it) {  // in either order
          KdkReduced r;
          sph::second_kicks(K, *it, r);
          sph::join(R, r);
        }
        const std::string what = std::string(to_string(isa)) + ", " +
                                 std::to_string(split.size()) + " ranges, gamma " +
                                 std::to_string(gamma);
        expect_same(expected, got, what.c_str());
        EXPECT_EQ(R.bounces, want.bounces) << what;
        EXPECT_EQ(R.disp2, want.disp2) << what;
        EXPECT_EQ(R.speed2, want.speed2) << what;
        EXPECT_EQ(R.accel2, want.accel2) << what;
        EXPECT_EQ(R.check.max_dev, want.check.max_dev) << what;
        EXPECT_EQ(R.check.worst, want.check.worst) << what;
        EXPECT_EQ(R.check.bad, want.check.bad) << what;
        EXPECT_EQ(R.check.outside, want.check.outside) << what;
      }
    }
  }
  set_isa(before);
}

}  // namespace
}  // namespace slosh::core
