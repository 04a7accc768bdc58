// The pair loop that runs (gather only, SIMD, every instruction set the machine has) against a
// direct evaluation of the seed paper's sums over every particle and every mirror image, with
// the kernels of kernel.hpp; and the instruction sets against each other, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/isa.hpp"
#include "slosh/core/kernel.hpp"
#include "slosh/core/run.hpp"
#include "slosh/core/sph.hpp"

#include "first_mode_shaking.hpp"
#include "jittered_state.hpp"

namespace slosh::core {
namespace {

struct Case {
  KernelType kernel;
  double artificial_viscosity;
  double density_diffusion;
  Isa isa;
  DiffusionForm form = DiffusionForm::kMolteniColagrossi;
};
void PrintTo(const Case& c, std::ostream* os) { *os << to_string(c.kernel) << " " << to_string(c.isa); }

// One neighbour seen by the direct sum: a fluid particle or a mirror image (seed eq. 14).
struct Point {
  double x, y, u, v, rho, p;
  bool ghost;
};

// Every particle and its images across the four walls and the four corners (those farther
// than h from every fluid particle contribute nothing, so all of them may be listed).
std::vector<Point> particles_and_images(const SimParams& p, const SimState& s) {
  const double L = p.tank.length, H = p.tank.height;
  const Particles& f = s.particles;
  std::vector<Point> all;
  for (int i = 0; i < p.particles; ++i) {
    const double x = f.x[i], y = f.y[i], u = f.u[i], v = f.v[i], rho = f.rho[i], pr = f.p[i];
    all.push_back({x, y, u, v, rho, pr, false});
    for (double mx : {0.0, -1.0, 2.0 * L})
      for (double my : {0.0, -1.0, 2.0 * H}) {
        if (mx == 0.0 && my == 0.0) continue;
        const double gx = mx == 0.0 ? x : (mx < 0.0 ? -x : mx - x);
        const double gy = my == 0.0 ? y : (my < 0.0 ? -y : my - y);
        all.push_back({gx, gy, mx == 0.0 ? u : -u, my == 0.0 ? v : -v, rho, pr, true});
      }
  }
  return all;
}

class PairForces : public ::testing::TestWithParam<Case> {};

// Seed eqs. 9, 10 and 12 summed directly for each fluid particle (with the delta-SPH diffusion
// of Molteni & Colagrossi 2009 and Monaghan's 1992 artificial viscosity when on): the engine's
// rates match them to round-off (1e-11 of the largest term; a missing neighbour or a wrong
// factor is larger by orders of magnitude).
TEST_P(PairForces, MatchTheDirectSum) {
  const Case c = GetParam();
  if (!isa_supported(c.isa)) GTEST_SKIP() << to_string(c.isa) << " is not supported here";
  // 40 across (an even count) and 45 (odd: the last group's second row is the padding row,
  // whose sums go nowhere; under AddressSanitizer a write past the rates would fail)
  for (int across : {40, 45}) {
    SCOPED_TRACE(testing::Message() << across << " across");
    const Isa before = current_isa();
    set_isa(c.isa);
    NumericsSpec n;
    n.kernel = c.kernel;
    n.particles_x = across;
    n.beta = c.kernel == KernelType::kSpiky ? 2.0 : 3.0;
    n.artificial_viscosity = c.artificial_viscosity;
    n.density_diffusion = c.density_diffusion;
    n.diffusion_form = c.form;
    const SimParams p = derive_params(TankSpec{}, FluidSpec{}, n);
    SimState s = jittered_state(p, 2024u);  // the paper tank
    const double a_g = 0.7;
    refresh_neighbours(p, s);
    ParticleRates rates;
    compute_rates(p, s, a_g, rates);
    set_isa(before);

    const std::vector<Point> all = particles_and_images(p, s);
    const SpikyKernel spiky(p.h);
    const WendlandC2Kernel wendland(p.h);
    const double h = p.h, eta2 = 0.01 * h * h, m = p.mass, mu = p.fluid.viscosity;
    double err_a = 0.0, scale_a = 0.0, err_r = 0.0, scale_r = 0.0, wall = 0.0;
    const Particles& f = s.particles;
    for (int i = 0; i < p.particles; ++i) {
      const Point a{f.x[i], f.y[i], f.u[i], f.v[i], f.rho[i], f.p[i], false};
      double ax = 0.0, ay = 0.0, ar = 0.0;
      for (const Point& b : all) {
        const double rx = a.x - b.x, ry = a.y - b.y, r = std::hypot(rx, ry);
        if (r >= h || r < 1e-12 * h) continue;
        const double dwdr = c.kernel == KernelType::kSpiky ? spiky.dwdr(r) : wendland.dwdr(r);
        const double gx = dwdr / r * rx, gy = dwdr / r * ry;
        const double du = a.u - b.u, dv = a.v - b.v;
        double dr = m * (du * gx + dv * gy);                            // eq. 9
        if (c.form == DiffusionForm::kMolteniColagrossi) {
          dr += 2.0 * n.density_diffusion * h * p.c0 * m / b.rho * (b.rho - a.rho) *
                (-dwdr * r / (r * r + eta2));                           // Molteni & Colagrossi
        } else if (!b.ghost) {
          // Fourtakas et al. (2019): fluid pairs, less the hydrostatic density difference
          // rho_b^H - rho_a^H = k ry + q ry^2 about a: k = rho0 rho_a g / (gamma (p_a + B)),
          // q = (1 - gamma) k^2 / (2 rho_a)
          const double k = p.fluid.density * a.rho * kGravity / (n.gamma * (a.p + p.b_tait));
          const double q = 0.5 * (1.0 - n.gamma) * k * k / a.rho;
          const double hydro = k * (a.y - b.y) + q * (a.y - b.y) * (a.y - b.y);
          dr += 2.0 * n.density_diffusion * h * p.c0 * m / b.rho * ((b.rho - a.rho) - hydro) *
                (-dwdr * r / (r * r + eta2));
        }
        double pp = m * (a.p / (a.rho * a.rho) + b.p / (b.rho * b.rho));  // eq. 10
        const double ur = du * rx + dv * ry;
        if (ur < 0.0)
          pp -= n.artificial_viscosity * h * p.c0 * m * ur /
                (0.5 * (a.rho + b.rho) * (r * r + eta2));
        const double vis = 2.0 * mu * m / (a.rho * b.rho) * dwdr * r / (r * r + eta2);  // eq. 12
        const double fx = -pp * gx + vis * du, fy = -pp * gy + vis * dv;
        ax += fx;
        ay += fy;
        ar += dr;
        scale_a = std::max(scale_a, std::abs(pp * gx));
        scale_r = std::max(scale_r, std::abs(dr));
        if (b.ghost) wall += m * fx;
      }
      err_a = std::max({err_a, std::abs(rates.du[i] - (ax - a_g)),
                        std::abs(rates.dv[i] - (ay - kGravity))});
      err_r = std::max(err_r, std::abs(rates.drho[i] - ar));
    }
    EXPECT_LT(err_a, 1e-11 * scale_a);
    EXPECT_LT(err_r, 1e-11 * scale_r);
    EXPECT_NEAR(s.diagnostics.wall_force, wall, 1e-11 * std::abs(wall) + 1e-11 * m * scale_a);
    EXPECT_GT(std::abs(wall), 0.0);
    if (across == 45) {
      EXPECT_EQ(p.particles % 2, 1) << p.particles;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    KernelsOptionsIsas, PairForces,
    ::testing::Values(Case{KernelType::kSpiky, 0.0, 0.0, Isa::kBaseline},
                      Case{KernelType::kSpiky, 0.1, 0.1, Isa::kBaseline},
                      Case{KernelType::kWendlandC2, 0.0, 0.0, Isa::kBaseline},
                      Case{KernelType::kWendlandC2, 0.1, 0.1, Isa::kBaseline},
                      Case{KernelType::kSpiky, 0.0, 0.0, Isa::kAvx2},
                      Case{KernelType::kSpiky, 0.1, 0.1, Isa::kAvx2},
                      Case{KernelType::kWendlandC2, 0.0, 0.0, Isa::kAvx2},
                      Case{KernelType::kWendlandC2, 0.1, 0.1, Isa::kAvx2},
                      Case{KernelType::kSpiky, 0.0, 0.0, Isa::kAvx512},
                      Case{KernelType::kSpiky, 0.1, 0.1, Isa::kAvx512},
                      Case{KernelType::kWendlandC2, 0.0, 0.0, Isa::kAvx512},
                      Case{KernelType::kWendlandC2, 0.1, 0.1, Isa::kAvx512},
                      Case{KernelType::kWendlandC2, 0.1, 0.1, Isa::kBaseline, DiffusionForm::kFourtakas},
                      Case{KernelType::kSpiky, 0.0, 0.1, Isa::kAvx2, DiffusionForm::kFourtakas},
                      Case{KernelType::kSpiky, 0.1, 0.1, Isa::kAvx512, DiffusionForm::kFourtakas}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return std::string(to_string(info.param.kernel)) +
             (info.param.artificial_viscosity > 0.0 ? "_av_delta_"
              : info.param.density_diffusion > 0.0 ? "_delta_" : "_plain_") +
             (info.param.form == DiffusionForm::kFourtakas ? "fourtakas_" : "") +
             to_string(info.param.isa);
    });

// The liquid at rest on the hydrostatic lattice: the diffusion of Molteni & Colagrossi diffuses
// the curvature of the hydrostatic stratification (the Tait law is not linear in depth), while
// the hydrostatic form of Fourtakas et al. (2019) leaves the column in equilibrium. What remains
// of it is the third-order remainder of its expansion about a, of relative size about
// ((gamma - 1) g h / c0^2)^2 = 1e-5 of the hydrostatic difference across h. Measured at 40
// across, interior particles (more than h from every wall and the surface): 7.3e-6 against
// 0.78 kg/m^3/s. The bound, 1e-3 of the first form's rate, lies far above that remainder and
// far below what an expansion to first order only leaves (0.12 of it, measured).
TEST(DensityDiffusion, HydrostaticFormKeepsTheColumnAtRest) {
  auto interior_rate = [](DiffusionForm form) {
    NumericsSpec n;
    n.kernel = KernelType::kWendlandC2;
    n.beta = 3.0;
    n.particles_x = 40;
    n.density_diffusion = 0.1;
    n.diffusion_form = form;
    const SimParams p = derive_params(TankSpec{}, FluidSpec{}, n);
    SimState s = make_initial_state(p);
    refresh_neighbours(p, s);
    ParticleRates rates;
    compute_rates(p, s, 0.0, rates);
    double worst = 0.0;
    for (int i = 0; i < p.particles; ++i) {
      const double x = s.particles.x[i], y = s.particles.y[i];
      const bool interior =
          x > p.h && x < p.tank.length - p.h && y > p.h && y < p.tank.fill_height - p.h;
      if (interior) worst = std::max(worst, std::abs(rates.drho[i]));
    }
    return worst;  // kg/m^3/s
  };
  const double molteni = interior_rate(DiffusionForm::kMolteniColagrossi);
  const double fourtakas = interior_rate(DiffusionForm::kFourtakas);
  EXPECT_GT(molteni, 0.0);
  EXPECT_LT(fourtakas, 1e-3 * molteni) << "Molteni " << molteni << ", Fourtakas " << fourtakas;
}

// Every instruction set does the same operations in the same order: a violent run of each
// integrator (near-resonant shaking, list rebuilds every few steps) gives the same bits on the
// baseline as on each wider set the machine has (AVX2: a group's rows one after the other on
// four lanes; AVX-512: side by side on eight).
TEST(PairForcesIsa, InstructionSetsGiveIdenticalRuns) {
  std::vector<Isa> wider;
  for (Isa isa : {Isa::kAvx2, Isa::kAvx512})
    if (isa_supported(isa)) wider.push_back(isa);
  if (wider.empty()) GTEST_SKIP() << "only the baseline is supported here";
  const Isa before = current_isa();
  const Accelerogram rec = first_mode_shaking(3.0, 601);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}};
  for (Integrator integrator : {Integrator::kAdamsBashforth4, Integrator::kSymplectic}) {
    NumericsSpec n;
    n.integrator = integrator;
    n.particles_x = 40;
    n.dt = 7.5e-5;
    n.density_diffusion = 0.1;
    if (integrator == Integrator::kSymplectic) {
      n.kernel = KernelType::kWendlandC2;
      n.beta = 3.0;
      n.time_step = TimeStepMode::kAuto;
    }
    const SimParams p = derive_params(TankSpec{}, FluidSpec{}, n, 3.0);
    set_isa(Isa::kBaseline);
    const RunResult base = run_sph(p, rec, out);
    ASSERT_EQ(base.status, RunStatus::kSucceeded) << base.reason;
    EXPECT_GT(base.diagnostics.steps, 100);
    for (Isa isa : wider) {
      set_isa(isa);
      const RunResult wide = run_sph(p, rec, out);
      EXPECT_EQ(base.probes[0].elevation, wide.probes[0].elevation)
          << to_string(integrator) << " " << to_string(isa);
      EXPECT_EQ(base.force, wide.force) << to_string(integrator) << " " << to_string(isa);
      EXPECT_EQ(base.diagnostics.max_density_deviation, wide.diagnostics.max_density_deviation);
    }
  }
  set_isa(before);
}

// The grouped list (sph/pair_forces.hpp): every fluid particle's row once, in sorted order,
// two rows per group, the padding slot only as the second row of the last group when the
// count is odd; each row holds exactly the particles and ghosts within h + skin (brute force
// over the sorted records), in its own lanes, and the padding everywhere else; the pairs within
// h that pairs_within_support() counts are exactly those.
TEST(NeighbourGroups, HoldEveryRowOnceWithExactlyItsNeighbours) {
  for (int across : {40, 45}) {
    NumericsSpec n;
    n.particles_x = across;
    const SimParams p = derive_params(TankSpec{}, FluidSpec{}, n);
    SimState s = jittered_state(p, 7u);
    refresh_neighbours(p, s);
    const NeighbourLists& nl = s.neighbours;
    const int total = p.particles + s.ghosts.count;
    std::vector<int> fluid_rows;
    for (int a = 0; a < total; ++a)
      if (nl.mat[4 * a + 3] == 0.0) fluid_rows.push_back(a);
    ASSERT_EQ(static_cast<int>(fluid_rows.size()), p.particles);
    const bool odd = p.particles % 2 == 1;
    ASSERT_EQ(nl.groups, (p.particles + 1) / 2) << across;
    for (int r = 0; r < p.particles; ++r) ASSERT_EQ(nl.group_rows[r], fluid_rows[r]) << r;
    if (odd) {
      EXPECT_EQ(nl.group_rows[p.particles], nl.pad_index);
    }
    const double reach2 = std::pow(p.h + nl.skin, 2);
    for (int g = 0; g < nl.groups; ++g) {
      const int k0 = nl.group_start[g], k1 = nl.group_start[g + 1];
      ASSERT_EQ((k1 - k0) % 8, 0);
      for (int q = 0; q < 2; ++q) {
        const int a = nl.group_rows[2 * g + q];
        std::vector<int> listed, expected;
        for (int k = k0 + 4 * q; k < k1; k += 8)
          for (int l = 0; l < 4; ++l)
            if (nl.entries[k + l] != 4 * nl.pad_index) listed.push_back(nl.entries[k + l] / 4);
        if (a != nl.pad_index)
          for (int b = 0; b < total; ++b) {
            const double rx = nl.kin[4 * a] - nl.kin[4 * b], ry = nl.kin[4 * a + 1] - nl.kin[4 * b + 1];
            if (b != a && rx * rx + ry * ry < reach2) expected.push_back(b);
          }
        std::sort(listed.begin(), listed.end());
        EXPECT_EQ(listed, expected) << "group " << g << " row " << q;
      }
    }
    if (across == 45) {
      EXPECT_TRUE(odd) << "45 across should give an odd count: " << p.particles;
    }
    // the kernel evaluations a pass makes: every fluid particle's pairs within h, brute force
    std::int64_t within = 0;
    for (int a : fluid_rows)
      for (int b = 0; b < total; ++b) {
        const double rx = nl.kin[4 * a] - nl.kin[4 * b], ry = nl.kin[4 * a + 1] - nl.kin[4 * b + 1];
        within += b != a && rx * rx + ry * ry < p.h * p.h;
      }
    EXPECT_EQ(pairs_within_support(p, s), within) << across;
  }
}

// The list entries a pass runs over, which the pipes' floors of docs/performance.md count, on
// the lattices of the three presets at rest: each row is padded to a multiple of four and a
// group's two rows to the longer one, so a group whose rows have n0 and n1 neighbours within
// h + skin holds 8 ceil(max(n0, n1) / 4) entries, n counted here by brute force.
TEST(NeighbourGroups, ListEntriesOfThePresetLatticesAtRest) {
  NumericsSpec paper;  // the defaults are the seed paper's
  NumericsSpec fast, accurate;
  fast.kernel = accurate.kernel = KernelType::kWendlandC2;
  fast.particles_x = 30;
  fast.beta = 3.0;
  accurate.particles_x = 80;
  accurate.beta = 4.0;
  const std::pair<const char*, NumericsSpec> lattices[] = {
      {"paper", paper}, {"fast", fast}, {"accurate", accurate}};
  for (const auto& [name, numerics] : lattices) {
    const SimParams p = derive_params(TankSpec{}, FluidSpec{}, numerics);
    SimState s = make_initial_state(p);
    refresh_neighbours(p, s);
    const NeighbourLists& nl = s.neighbours;
    const int total = p.particles + s.ghosts.count;
    const double reach2 = std::pow(p.h + nl.skin, 2);
    auto neighbours = [&](int a) {
      if (a == nl.pad_index) return 0;
      int count = 0;
      for (int b = 0; b < total; ++b) {
        const double rx = nl.kin[4 * a] - nl.kin[4 * b], ry = nl.kin[4 * a + 1] - nl.kin[4 * b + 1];
        count += b != a && rx * rx + ry * ry < reach2;
      }
      return count;
    };
    std::int64_t expected = 0;
    for (int g = 0; g < nl.groups; ++g) {
      const int longer = std::max(neighbours(nl.group_rows[2 * g]), neighbours(nl.group_rows[2 * g + 1]));
      expected += 8 * ((longer + 3) / 4);
    }
    const int entries = nl.group_start[nl.groups];
    EXPECT_EQ(entries, expected) << name;
    std::printf("[ measured ] list entries a pass runs over at rest, %s: %d for %d particles"
                " (%.1f a particle; %lld pairs within h)\n",
                name, entries, p.particles, double(entries) / p.particles,
                static_cast<long long>(pairs_within_support(p, s)));
  }
}

// The particles' slots (Particles): each rebuild moves every particle to the slot of its row,
// with its integrator data, and the cell sort and the ghosts take the particles in the order
// of their ids, so where a particle is stored changes nothing. A state whose slots are shuffled
// before the first step steps to the same bits, particle by particle, as the state itself,
// for both integrators over several rebuilds; slot r holds the particle of row r.
TEST(ParticleSlots, WhereAParticleIsStoredChangesNoBit) {
  for (Integrator integrator : {Integrator::kAdamsBashforth4, Integrator::kSymplectic}) {
    NumericsSpec n;
    n.particles_x = 40;
    n.integrator = integrator;
    const SimParams p = derive_params(TankSpec{}, FluidSpec{}, n);
    SimState s = jittered_state(p, 11u);
    SimState shuffled = s;
    // a fixed permutation of the slots: reversed, then every third pair swapped
    std::vector<int> from(p.particles);
    for (int i = 0; i < p.particles; ++i) from[i] = p.particles - 1 - i;
    for (int i = 0; i + 1 < p.particles; i += 3) std::swap(from[i], from[i + 1]);
    Particles& f = shuffled.particles;
    const Particles original = f;
    for (int i = 0; i < p.particles; ++i) {
      f.x[i] = original.x[from[i]];
      f.y[i] = original.y[from[i]];
      f.u[i] = original.u[from[i]];
      f.v[i] = original.v[from[i]];
      f.rho[i] = original.rho[from[i]];
      f.p[i] = original.p[from[i]];
      f.id[i] = original.id[from[i]];
    }
    for (int k = 0; k < 400; ++k) {
      const GroundAccel a_g{1.5 * std::sin(40.0 * s.time), 0.0};
      ASSERT_TRUE(step(p, s, a_g).ok) << k;
      ASSERT_TRUE(step(p, shuffled, a_g).ok) << k;
      const NeighbourLists& nl = s.neighbours;  // row r's particle in slot r
      for (int r = 0; r < p.particles; ++r) ASSERT_EQ(nl.order[nl.group_rows[r]], r) << r;
    }
    EXPECT_GE(s.neighbours.rebuilds, 3) << to_string(integrator);
    const std::vector<int> a = slots_by_id(s.particles), b = slots_by_id(shuffled.particles);
    int differ = 0;
    for (int j = 0; j < p.particles; ++j) {
      const Particles &ps = s.particles, &qs = shuffled.particles;
      differ += ps.x[a[j]] != qs.x[b[j]] || ps.y[a[j]] != qs.y[b[j]] ||
                ps.u[a[j]] != qs.u[b[j]] || ps.v[a[j]] != qs.v[b[j]] ||
                ps.rho[a[j]] != qs.rho[b[j]];
    }
    EXPECT_EQ(differ, 0) << to_string(integrator);
    // and the stored order is the same in both: the rows', whatever the start
    EXPECT_EQ(s.particles.id, shuffled.particles.id) << to_string(integrator);
  }
}

}  // namespace
}  // namespace slosh::core
