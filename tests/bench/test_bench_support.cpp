// The helpers of the validation benches (bench/support): the Pareto front, the SVG writer's
// ticks and charts, and the signal measurements, on small inputs whose answers are known.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "support/analysis.hpp"
#include "support/cases.hpp"
#include "support/pareto.hpp"
#include "support/svg.hpp"

namespace slosh::bench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ParetoFront, KeepsOnlyNonDominatedPointsByCost) {
  // (cost, error): c dominates b; e is dominated by a; f fails (NaN); d is the fastest
  const std::vector<CostError> points = {
      {10.0, 0.01},  // a: front (most accurate)
      {5.0, 0.10},   // b: dominated by c
      {4.0, 0.05},   // c: front
      {1.0, 0.50},   // d: front (fastest)
      {12.0, 0.02},  // e: dominated by a
      {0.5, kNaN},   // f: failed, ignored
  };
  const std::vector<std::size_t> front = pareto_front(points);
  EXPECT_EQ(front, (std::vector<std::size_t>{3, 2, 0}));
}

TEST(ParetoFront, EqualCostKeepsTheMoreAccurateAndDuplicatesOnce) {
  const std::vector<CostError> points = {{2.0, 0.3}, {2.0, 0.1}, {2.0, 0.1}, {3.0, 0.1}};
  EXPECT_EQ(pareto_front(points), (std::vector<std::size_t>{1}));
  EXPECT_TRUE(pareto_front({}).empty());
}

TEST(SvgTicks, LogAxisGivesDecadesAndLinearAxisRoundSteps) {
  svg::Axis log_axis{0.9, 1100.0, true, ""};
  EXPECT_EQ(svg::ticks(log_axis), (std::vector<double>{1.0, 10.0, 100.0, 1000.0}));
  svg::Axis narrow{0.15, 0.9, true, ""};
  EXPECT_EQ(svg::ticks(narrow), (std::vector<double>{0.2, 0.5}));
  svg::Axis lin{-0.1, 0.2, false, ""};
  const std::vector<double> t = svg::ticks(lin);
  ASSERT_EQ(t.size(), 4u);  // at most about five ticks: step 0.1, not 0.05
  EXPECT_NEAR(t[0], -0.1, 1e-12);
  EXPECT_EQ(t[1], 0.0);
  EXPECT_NEAR(t[3], 0.2, 1e-12);
}

TEST(SvgChart, ScatterHasOneMarkerPerPointTheFrontAndEscapedLabels) {
  const std::vector<svg::ScatterPoint> points = {
      {1.0, 0.5, "fast", false}, {10.0, 0.01, "paper <60>", true}, {5.0, kNaN, "diverged", false}};
  const std::string s =
      svg::scatter_chart("t", {0.5, 20.0, true, "x"}, {0.005, 1.0, true, "y"}, points, {0, 1});
  EXPECT_EQ(s.rfind("<?xml", 0), 0u);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
  EXPECT_NE(s.find("paper &lt;60&gt;"), std::string::npos);
  EXPECT_NE(s.find("diverged (failed)"), std::string::npos);
  // two data markers and the three legend markers
  std::size_t circles = 0;
  for (std::size_t p = s.find("<circle"); p != std::string::npos; p = s.find("<circle", p + 1))
    ++circles;
  EXPECT_EQ(circles, 5u);
  EXPECT_NE(s.find("<polyline"), std::string::npos);  // the front
}

TEST(Analysis, ObservedOrderOfAPowerLaw) {
  const std::vector<double> n = {30, 60, 120}, e = {0.4, 0.1, 0.025};  // e ~ n^-2
  const std::vector<double> p = observed_orders(n, e);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0], 2.0, 1e-12);
  EXPECT_NEAR(p[1], 2.0, 1e-12);
  EXPECT_NEAR(fitted_order(n, e), 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(observed_orders({30, 60}, {0.1, 0.0})[0]));
}

TEST(Analysis, FreeOscillationRecoversFrequencyAndDamping) {
  const double f = 1.13, zeta = 0.01, w = 2 * kPi * f;
  std::vector<double> t, y;
  for (int i = 0; i <= 2000; ++i) {
    t.push_back(0.005 * i);
    y.push_back(0.008 * std::exp(-zeta * w * t.back()) * std::cos(w * t.back()));
  }
  const FreeOscillation o = analyse_free_oscillation(t, y, 0.6);
  EXPECT_NEAR(o.frequency / f, 1.0, 1e-3);
  EXPECT_NEAR(o.damping_ratio, zeta, 1e-3);
}

// Two components whose frequencies differ by less than one cycle over the window: fitted
// together, each is recovered; the one-frequency fit of the first takes in part of the second.
TEST(Analysis, HarmonicsFittedTogetherDoNotLeak) {
  const double f = 0.79, g = 1.18;  // 5 s window: two cycles of their difference
  std::vector<double> t, y;
  for (int i = 0; i <= 1400; ++i) {
    t.push_back(0.005 * i);
    y.push_back(0.009 * std::cos(2 * kPi * f * t.back() - 0.4) +
                0.0025 * std::cos(2 * kPi * g * t.back() + 1.1) + 0.0005);
  }
  const std::vector<Harmonic> h = fit_harmonics(t, y, {f, g}, 2.0, 7.0);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_NEAR(h[0].amplitude, 0.009, 1e-12);
  EXPECT_NEAR(h[0].phase, 0.4, 1e-9);
  EXPECT_NEAR(h[1].amplitude, 0.0025, 1e-12);
  EXPECT_NEAR(h[1].phase, -1.1, 1e-9);
  EXPECT_GT(std::abs(fit_harmonic(t, y, f, 2.0, 7.0).amplitude - 0.009), 1e-5);
  // the free component's frequency unknown within a few %: fit_forced finds it on its grid
  // (steps of 0.0025 of the guess) and the forced component with it
  double found = 0.0;
  const Harmonic forced = fit_forced(t, y, f, g / 1.03, 2.0, 7.0, &found);
  EXPECT_NEAR(found, g, 0.0013 * g / 1.03);
  EXPECT_NEAR(forced.amplitude, 0.009, 2e-5);
  EXPECT_NEAR(forced.phase, 0.4, 2e-3);
}

TEST(Analysis, HarmonicFitAndTraceComparison) {
  const double f = 0.8;
  std::vector<double> t, y, ref;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(0.01 * i);
    y.push_back(0.02 * std::cos(2 * kPi * f * t.back() - 0.3) + 0.001);
    ref.push_back(0.02 * std::cos(2 * kPi * f * t.back() - 0.3));
  }
  const Harmonic h = fit_harmonic(t, y, f, 2.0, 10.0);
  EXPECT_NEAR(h.amplitude, 0.02, 1e-9);
  EXPECT_NEAR(h.phase, 0.3, 1e-9);
  const TraceError e = compare_traces(t, y, t, ref, 0.0, 10.0);
  EXPECT_NEAR(e.rms, 0.001, 1e-12);  // a constant offset
  EXPECT_NEAR(e.peak_error, 0.001, 1e-12);
  EXPECT_NEAR(e.rms_relative, 0.001 / (0.02 / std::sqrt(2.0)), 2e-3);
  EXPECT_NEAR(interpolate({0.0, 1.0}, {0.0, 2.0}, 0.25), 0.5, 1e-15);
}

TEST(ParallelFor, CallsEveryIndexOnceOnAnyNumberOfThreads) {
  for (int jobs : {1, 3, 8}) {
    std::vector<int> calls(5, 0);
    parallel_for(5, jobs, [&](int i) { ++calls[i]; });  // distinct elements: no data race
    EXPECT_EQ(calls, std::vector<int>(5, 1)) << jobs << " jobs";
  }
}

TEST(Configs, PaperDtIsThePapersAndScalesWithDxAndSoundSpeed) {
  const core::TankSpec paper;
  EXPECT_NEAR(paper_dt(paper, 60), 5e-5, 1e-18);
  EXPECT_NEAR(paper_dt(paper, 120), 2.5e-5, 1e-18);
  // the Faltinsen tank: dx = 1.73/60, c0 = sqrt(200 g 0.6): the same c0 dt / dx as the paper
  const core::TankSpec tank{1.73, 1.0, 1.15, 0.6};
  const core::SimParams p = make_params(Config("x", 60), tank, 0.0);
  const core::SimParams q = make_params(Config("paper", 60), paper, 0.0);
  EXPECT_NEAR(p.c0 * p.dt / p.dx, q.c0 * q.dt / q.dx, 1e-12);
  const core::SimParams b = make_params(Config("b4", 60, 2.0, beta(4)), paper, 0.0);
  EXPECT_EQ(b.numerics.beta, 4.0);
  EXPECT_NEAR(b.dt, 1e-4, 1e-18);
}

TEST(Analysis, MissingReferenceFileIsNamed) {
  try {
    read_two_columns("/nonexistent/data.csv");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/data.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace slosh::bench
