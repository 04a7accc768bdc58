// Linear modal sloshing (THEORY.md section 1): frequencies, the static tilt, harmonic steady
// states, energy, free decay, and agreement with the reference script linear_ref.py.
#include <gtest/gtest.h>

#include <ostream>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "slosh/core/linear_model.hpp"

namespace slosh::core {
namespace {

constexpr double kPi = std::numbers::pi;

// Probes at the left wall, a quarter length, the centre, the right wall and x = 0.3 m.
OutputSpec output_every(double interval) {
  OutputSpec out;
  out.interval = interval;
  out.probes = {{"left", 0.0}, {"quarter", 0.1}, {"centre", 0.2}, {"right", 0.4}, {"x03", 0.3}};
  return out;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The sum over the first `modes` odd n of 8/(pi^2 n^2): the truncated static wall elevation
// in units of a L / (2 g).
double truncated_tilt_fraction(int modes) {
  double s = 0.0;
  for (int j = 0; j < modes; ++j) {
    const double n = 2.0 * j + 1.0;
    s += 8.0 / (kPi * kPi * n * n);
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// linear_ref.py plumbing

const std::string kScript = std::string(SLOSH_SHARED_DIR) + "/tools/linear_ref.py";

bool reference_available() {
  return std::filesystem::exists(kScript) &&
         std::system("python3 -c 'import math' > /dev/null 2>&1") == 0;
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "slosh_linear_" + std::to_string(::getpid()) + "_" + name;
}

void write_accel_csv(const std::string& path, const std::vector<double>& t,
                     const std::vector<double>& a) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr) << path;
  std::fprintf(f, "t,a\n");
  for (std::size_t k = 0; k < t.size(); ++k) std::fprintf(f, "%.17g,%.17g\n", t[k], a[k]);
  std::fclose(f);
}

struct ReferenceRun {
  int status = -1;
  std::vector<std::vector<double>> rows;  // t, eta_left, eta_right, probes..., F_per_B
};

// Runs linear_ref.py with the given arguments and parses its CSV (one header line).
ReferenceRun run_reference(const std::string& args) {
  ReferenceRun run;
  const std::string cmd = "python3 '" + kScript + "' " + args + " 2>/dev/null";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return run;
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) text += buf;
  run.status = ::pclose(pipe);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);  // header
  while (std::getline(lines, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    if (!row.empty()) run.rows.push_back(std::move(row));
  }
  return run;
}

// Runs linear_ref.py on the record (t, a) written to a temporary CSV named after `name`, with
// the model arguments `args` (--accel is added), and removes the file.
ReferenceRun run_reference_on(const std::string& name, const std::vector<double>& t,
                              const std::vector<double>& a, const std::string& args) {
  const std::string csv = temp_path(name + ".csv");
  write_accel_csv(csv, t, a);
  ReferenceRun ref = run_reference(args + " --accel '" + csv + "'");
  std::filesystem::remove(csv);
  return ref;
}

// Largest differences between a run and the reference at their common output times.
struct Agreement {
  std::size_t common = 0;
  double eta_left = 0.0;  // m
  double eta_x03 = 0.0;   // m
  double force = 0.0;     // N/m
};

// Reference columns: t, eta_left, eta_right, eta(x_theory = 0.1 m), F_per_B.
Agreement compare(const RunResult& r, const ReferenceRun& ref) {
  Agreement agr;
  std::size_t i = 0;
  for (const std::vector<double>& row : ref.rows) {
    while (i < r.time.size() && r.time[i] < row[0] - 1e-7) ++i;
    if (i == r.time.size()) break;
    if (std::abs(r.time[i] - row[0]) > 1e-7) continue;
    ++agr.common;
    agr.eta_left = std::max(agr.eta_left, std::abs(r.probes[0].elevation[i] - row[1]));
    agr.eta_x03 = std::max(agr.eta_x03, std::abs(r.probes[4].elevation[i] - row[3]));
    agr.force = std::max(agr.force, std::abs(r.force[i] - row[4]));
  }
  return agr;
}

std::vector<double> column(const ReferenceRun& ref, std::size_t c) {
  std::vector<double> v;
  for (const std::vector<double>& row : ref.rows) v.push_back(row[c]);
  return v;
}

// ---------------------------------------------------------------------------------------------

// THEORY.md section 6 table: f1 = 1.13131 Hz for L = 0.4 m, h = 0.1 m.
TEST(LinearModes, FirstModeFrequencyMatchesTable) {
  EXPECT_NEAR(sloshing_omega(0.4, 0.1, 1) / (2.0 * kPi), 1.13131, 1e-5);
}

TEST(LinearModes, AntisymmetricModesAreOddWithExactParticipation) {
  const std::vector<SloshMode> modes = antisymmetric_modes(0.4, 0.1, 4);
  ASSERT_EQ(modes.size(), 4u);
  for (std::size_t j = 0; j < modes.size(); ++j) {
    const int n = 2 * static_cast<int>(j) + 1;
    EXPECT_EQ(modes[j].n, n);
    EXPECT_DOUBLE_EQ(modes[j].k, n * kPi / 0.4);
    EXPECT_DOUBLE_EQ(modes[j].omega, sloshing_omega(0.4, 0.1, n));
    // omega^2 = g k tanh(k h) and P_n / omega_n^2 = 4 L / (n^2 pi^2 g) (THEORY.md 1.3)
    EXPECT_NEAR(modes[j].omega * modes[j].omega,
                kGravity * modes[j].k * std::tanh(modes[j].k * 0.1), 1e-12);
    EXPECT_NEAR(modes[j].participation / (modes[j].omega * modes[j].omega),
                4.0 * 0.4 / (n * n * kPi * kPi * kGravity), 1e-15);
  }
}

// A constant acceleration with heavy damping settles to the tilted surface eta = -(a/g) x_theory:
// eta_left = a L / (2 g) within the truncation of the mode sum, and F/B = rho L h a.
TEST(LinearStatic, HeavilyDampedConstantAccelerationTiltsTheSurface) {
  const double a = 0.1, dt = 0.01;
  const Accelerogram record = Accelerogram::uniform(dt, std::vector<double>(4001, a));
  const LinearSpec spec{0.7, 200};
  const RunResult r = run_linear(TankSpec{}, FluidSpec{}, spec, record, output_every(0.1));
  ASSERT_EQ(r.status, RunStatus::kSucceeded);
  const double target = a * 0.4 / (2.0 * kGravity);
  const double left = r.probes[0].elevation.back();
  EXPECT_NEAR(left / (target * truncated_tilt_fraction(200)), 1.0, 1e-9);
  EXPECT_NEAR(left / target, 1.0, 3e-3);
  EXPECT_NEAR(r.probes[1].elevation.back() / (target / 2.0), 1.0, 1e-4);
  EXPECT_NEAR(r.probes[2].elevation.back(), 0.0, 1e-15);
  EXPECT_NEAR(r.probes[3].elevation.back(), -left, 1e-15);
  EXPECT_NEAR(r.force.back() / (1000.0 * 0.4 * 0.1 * a), 1.0, 1e-9);
  EXPECT_NEAR(r.diagnostics.kinetic_energy.back(), 0.0, 1e-20);
}

// Steady state of a_g = A sin(Omega t) for one mode: |beta_1| = P_1 A / sqrt((w^2 - Omega^2)^2
// + (2 zeta w Omega)^2) (THEORY.md 1.3), below, at and above resonance.
class LinearHarmonic : public ::testing::TestWithParam<double> {};

TEST_P(LinearHarmonic, SteadyStateAmplitudeMatchesFormula) {
  const double ratio = GetParam(), zeta = 0.05, amp = 0.05, dt = 0.001, duration = 80.0;
  const SloshMode mode = antisymmetric_modes(0.4, 0.1, 1).front();
  const double big_omega = ratio * mode.omega;
  std::vector<double> a(static_cast<std::size_t>(std::lround(duration / dt)) + 1);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = amp * std::sin(big_omega * double(k) * dt);
  const RunResult r = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{zeta, 1},
                                 Accelerogram::uniform(dt, a), output_every(dt));
  const double w2 = mode.omega * mode.omega;
  const double expected =
      mode.participation * amp /
      std::hypot(w2 - big_omega * big_omega, 2.0 * zeta * mode.omega * big_omega);
  double late = 0.0;
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    if (r.time[i] > duration - 10.0) late = std::max(late, std::abs(r.probes[0].elevation[i]));
  }
  EXPECT_NEAR(late / expected, 1.0, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(LinearRatios, LinearHarmonic, ::testing::Values(0.5, 1.0, 1.7));

// Output times are t0 + j interval up to the record's end, merged exactly into the stepping.
TEST(LinearOutput, TimesFollowTheRecordAndInterval) {
  std::vector<double> a(101);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = std::sin(0.3 * double(k));
  const Accelerogram record = Accelerogram::uniform(0.01, a, 2.0);
  const RunResult r = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{}, record,
                                 output_every(0.025));
  EXPECT_EQ(r.model, "linear");
  EXPECT_EQ(r.status, RunStatus::kSucceeded);
  ASSERT_EQ(r.time.size(), 41u);
  EXPECT_DOUBLE_EQ(r.time.front(), 2.0);
  EXPECT_NEAR(r.time.back(), 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.end_time, r.time.back());
  EXPECT_EQ(r.force.size(), r.time.size());
  EXPECT_EQ(r.diagnostics.kinetic_energy.size(), r.time.size());
  ASSERT_EQ(r.probes.size(), 5u);
  for (const ProbeSeries& p : r.probes) EXPECT_EQ(p.elevation.size(), r.time.size());
  // 101 samples plus the 20 outputs between samples
  EXPECT_EQ(r.diagnostics.steps, 120);
  // the antisymmetric modes: a node at the centre, eta_right = -eta_left
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    EXPECT_NEAR(r.probes[2].elevation[i], 0.0, 1e-15);
    EXPECT_NEAR(r.probes[3].elevation[i], -r.probes[0].elevation[i], 1e-15);
  }

  const RunResult coarse = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{}, record,
                                      output_every(0.03));
  ASSERT_EQ(coarse.time.size(), 34u);
  EXPECT_NEAR(coarse.end_time, 2.99, 1e-12);
  EXPECT_EQ(coarse.diagnostics.steps, 100);
}

// Splitting a linear segment at an output time changes nothing: outputs every 0.025 s and
// every 0.01 s agree at the common times to round-off.
TEST(LinearOutput, ExtraBreakpointsDoNotChangeTheSolution) {
  std::vector<double> a(801);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double t = 0.01 * double(k);
    a[k] = 0.8 * std::sin(2.0 * kPi * 1.1 * t) + 0.3 * std::cos(2.0 * kPi * 3.7 * t);
  }
  const Accelerogram record = Accelerogram::uniform(0.01, a);
  const RunResult fine = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{}, record,
                                    output_every(0.01));
  const RunResult split = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{}, record,
                                     output_every(0.025));
  const double peak = max_abs(fine.probes[0].elevation);
  ASSERT_GT(peak, 1e-3);
  for (std::size_t j = 0; j < split.time.size(); j += 2) {
    const std::size_t i = static_cast<std::size_t>(std::lround(split.time[j] / 0.01));
    EXPECT_NEAR(split.probes[0].elevation[j], fine.probes[0].elevation[i], 1e-12 * peak);
    EXPECT_NEAR(split.force[j], fine.force[i], 1e-10 * max_abs(fine.force));
  }
}

TEST(LinearOutput, TankAtRestStaysAtRest) {
  const Accelerogram record = Accelerogram::uniform(0.01, std::vector<double>(500, 0.0));
  const RunResult r = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{}, record,
                                 output_every(0.01));
  ASSERT_EQ(r.status, RunStatus::kSucceeded);
  for (const ProbeSeries& p : r.probes) EXPECT_EQ(max_abs(p.elevation), 0.0);
  EXPECT_EQ(max_abs(r.force), 0.0);
  EXPECT_EQ(max_abs(r.diagnostics.kinetic_energy), 0.0);
}

// Undamped single mode after a pulse: kinetic energy rho L beta'^2 / (4 k tanh kh) plus the
// potential energy rho g L beta^2 / 4 (per unit breadth) stays constant.
TEST(LinearEnergy, UndampedModeConservesEnergyAfterPulse) {
  const double dt = 0.005;
  std::vector<double> a(2001, 0.0);
  for (std::size_t k = 0; k <= 100; ++k) a[k] = 0.5 * std::sin(kPi * double(k) / 100.0);
  const RunResult r = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{0.0, 1},
                                 Accelerogram::uniform(dt, a), output_every(dt));
  std::vector<double> total;
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    if (r.time[i] < 0.5 + 1e-9) continue;
    const double eta = r.probes[0].elevation[i];
    total.push_back(r.diagnostics.kinetic_energy[i] + 1000.0 * kGravity * 0.4 * eta * eta / 4.0);
  }
  ASSERT_FALSE(total.empty());
  ASSERT_GT(total.front(), 0.0);
  for (double e : total) EXPECT_NEAR(e / total.front(), 1.0, 1e-9);
}

// Free decay from the tilt eta_0 = -theta (x - L/2) (THEORY.md 1.3, Faltinsen 1978).
TEST(LinearFreeDecay, InitialSurfaceIsTheTilt) {
  const double theta = 0.01, L = 0.4;
  EXPECT_NEAR(linear_free_decay(L, 0.1, theta, 0.02, 200, 0.0, 0.0) / (theta * L / 2.0), 1.0,
              3e-3);
  EXPECT_NEAR(linear_free_decay(L, 0.1, theta, 0.02, 200, 0.1, 0.0) / (theta * L / 4.0), 1.0,
              1e-4);
  EXPECT_NEAR(linear_free_decay(L, 0.1, theta, 0.02, 200, 0.2, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(linear_free_decay(L, 0.1, theta, 0.02, 200, L, 0.0),
              -linear_free_decay(L, 0.1, theta, 0.02, 200, 0.0, 0.0), 1e-15);
}

// Mode 1 alone: zero crossings are pi / omega_d apart and each damped period shrinks the
// amplitude by exp(-zeta omega T_d).
TEST(LinearFreeDecay, PeriodAndDecayOfTheFirstMode) {
  const double L = 0.4, h = 0.1, theta = 0.01, zeta = 0.02;
  const double omega = sloshing_omega(L, h, 1);
  const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
  const double period = 2.0 * kPi / omega_d;
  auto eta = [&](double t) { return linear_free_decay(L, h, theta, zeta, 1, 0.0, t); };
  // bisection for the zero crossing in each half period
  auto crossing = [&](double lo, double hi) {
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((eta(lo) > 0.0) == (eta(mid) > 0.0)) lo = mid; else hi = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double t1 = crossing(0.05 * period, 0.5 * period);
  const double t3 = crossing(1.05 * period, 1.5 * period);
  EXPECT_NEAR(t3 - t1, period, 1e-12);
  EXPECT_NEAR(period, 1.0 / 1.13131, 1e-3);
  EXPECT_NEAR(eta(0.3 + period) / eta(0.3), std::exp(-zeta * omega * period), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// agreement with linear_ref.py (THEORY.md's companion script); its x runs from -L/2, so the
// probe at x = 0.3 m from the left wall is --probe 0.1.

struct ReferenceCase {
  const char* name;
  double interval;   // s between outputs
  bool nonuniform;   // jittered sample times
};
// Test names in ctest read the case name, not its bytes.
void PrintTo(const ReferenceCase& c, std::ostream* os) { *os << c.name; }

class LinearReference : public ::testing::TestWithParam<ReferenceCase> {};

TEST_P(LinearReference, SyntheticRecordMatchesLinearRef) {
  if (!reference_available()) GTEST_SKIP() << "python3 or " << kScript << " not available";
  const ReferenceCase c = GetParam();
  const double zeta = 0.01;
  const int modes = 12;
  std::vector<double> t(801), a(801);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double jitter = c.nonuniform && k % 3 == 1 ? 0.0037 : 0.0;
    t[k] = 0.01 * double(k) + jitter;
    a[k] = 1.2 * std::sin(2.0 * kPi * 1.1 * t[k]) * std::exp(-0.3 * t[k]) +
           0.4 * std::sin(2.0 * kPi * 3.7 * t[k]) + (k % 50 == 7 ? 0.6 : 0.0);
  }
  const ReferenceRun ref = run_reference_on(
      c.name, t, a, "--L 0.4 --h 0.1 --zeta 0.01 --modes 12 --force --probe 0.1");
  ASSERT_EQ(ref.status, 0);
  ASSERT_EQ(ref.rows.size(), t.size());

  const Accelerogram record = c.nonuniform ? Accelerogram::sampled(t, a)
                                           : Accelerogram::uniform(0.01, a);
  const RunResult r = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{zeta, modes}, record,
                                 output_every(c.interval));
  ASSERT_EQ(r.status, RunStatus::kSucceeded);
  const Agreement agr = compare(r, ref);
  EXPECT_GE(agr.common, c.nonuniform ? 200u : 150u);
  const double eta_peak = max_abs(column(ref, 1)), force_peak = max_abs(column(ref, 4));
  ASSERT_GT(eta_peak, 1e-3);
  EXPECT_LE(agr.eta_left, 1e-6 * eta_peak);
  EXPECT_LE(agr.eta_x03, 1e-6 * eta_peak);
  EXPECT_LE(agr.force, 1e-6 * force_peak);
  if (c.interval == 0.01 && !c.nonuniform) {
    EXPECT_NEAR(max_abs(r.probes[0].elevation), eta_peak, 1e-6 * eta_peak);
  }
  RecordProperty("eta_left_rel", std::to_string(agr.eta_left / eta_peak));
  RecordProperty("force_rel", std::to_string(agr.force / force_peak));
  std::printf("[ linear_ref ] %s: %zu common times, max|d eta_left| = %.3g m (%.3g of peak), "
              "max|d F| = %.3g N/m (%.3g of peak)\n",
              c.name, agr.common, agr.eta_left, agr.eta_left / eta_peak, agr.force,
              agr.force / force_peak);
}

INSTANTIATE_TEST_SUITE_P(
    LinearCases, LinearReference,
    ::testing::Values(ReferenceCase{"uniform", 0.01, false},
                      ReferenceCase{"split_outputs", 0.025, false},
                      ReferenceCase{"nonuniform", 0.01, true}),
    [](const ::testing::TestParamInfo<ReferenceCase>& info) { return info.param.name; });

// The El Centro 1940 record (PEER AT2, g units, dt = 0.01 s), parsed here in a few lines since
// record parsing belongs to slosh_io.
TEST(LinearReferenceElCentro, MatchesLinearRef) {
  const std::string at2 = std::string(SLOSH_SHARED_DIR) + "/data/ground_motions/I-ELC180.AT2";
  if (!reference_available() || !std::filesystem::exists(at2)) {
    GTEST_SKIP() << "python3, linear_ref.py or " << at2 << " not available";
  }
  std::ifstream in(at2);
  std::string line;
  for (int i = 0; i < 4; ++i) std::getline(in, line);
  std::vector<double> t, a;
  double value = 0.0;
  while (in >> value) {
    t.push_back(0.01 * double(a.size()));
    a.push_back(value * kGravity);
  }
  ASSERT_EQ(a.size(), 4000u);
  const ReferenceRun ref = run_reference_on(
      "elcentro", t, a, "--L 0.4 --h 0.1 --zeta 0.005 --modes 25 --force --probe 0.1");
  ASSERT_EQ(ref.status, 0);
  ASSERT_EQ(ref.rows.size(), a.size());

  const RunResult r = run_linear(TankSpec{}, FluidSpec{}, LinearSpec{0.005, 25},
                                 Accelerogram::uniform(0.01, a), output_every(0.01));
  ASSERT_EQ(r.status, RunStatus::kSucceeded);
  const Agreement agr = compare(r, ref);
  EXPECT_EQ(agr.common, a.size());
  const double eta_peak = max_abs(column(ref, 1)), force_peak = max_abs(column(ref, 4));
  EXPECT_NEAR(max_abs(r.probes[0].elevation), eta_peak, 1e-6 * eta_peak);
  EXPECT_LE(agr.eta_left, 1e-6 * eta_peak);
  EXPECT_LE(agr.eta_x03, 1e-6 * eta_peak);
  EXPECT_LE(agr.force, 1e-6 * force_peak);
  std::printf("[ linear_ref ] El Centro: peak |eta_left| = %.6g m (ref %.6g), max|d eta_left| = "
              "%.3g (%.3g of peak), max|d F| = %.3g N/m (%.3g of peak %.4g)\n",
              max_abs(r.probes[0].elevation), eta_peak, agr.eta_left, agr.eta_left / eta_peak,
              agr.force, agr.force / force_peak, force_peak);
}

// The free decay of linear_free_decay() against linear_ref.py --free-decay (50 modes).
TEST(LinearReferenceFreeDecay, MatchesLinearRef) {
  if (!reference_available()) GTEST_SKIP() << "python3 or " << kScript << " not available";
  const double theta = 0.01, zeta = 0.02;
  const ReferenceRun ref = run_reference("--L 0.4 --h 0.1 --zeta 0.02 --modes 50 "
                                         "--free-decay 0.01 --dur 5 --dt 0.01 --probe -0.1");
  ASSERT_EQ(ref.status, 0);
  ASSERT_EQ(ref.rows.size(), 501u);
  double diff = 0.0;
  for (const std::vector<double>& row : ref.rows) {
    diff = std::max(diff, std::abs(linear_free_decay(0.4, 0.1, theta, zeta, 50, 0.0, row[0]) -
                                   row[1]));
    diff = std::max(diff, std::abs(linear_free_decay(0.4, 0.1, theta, zeta, 50, 0.1, row[0]) -
                                   row[3]));
  }
  EXPECT_LE(diff, 1e-6 * theta * 0.4 / 2.0);
}

}  // namespace
}  // namespace slosh::core
