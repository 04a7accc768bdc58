// bench_pass: the pair loop's passes alone, on a fixed state, in cycles per block of eight
// list entries, the unit of the pipes' floors of docs/performance.md.
//
// A preset's run in the paper tank (0.4 m long, 0.1 m of water) is stepped under
// 0.5 sin(2 pi t) m/s^2 for --warm seconds (after the preset's settling, on the portable
// path), so that the list is that of a sloshing liquid; then each pass of the preset's
// integrator (AB4: the fused pass; symplectic: gradient, continuity, force) runs --calls times
// over every group of the list on the calling thread, --repeat times, interleaved pass by pass. The
// median per call is printed as time, as cycles per block at the core clock (core_clock.hpp), and
// as kernel evaluations per second. The list and the records do not change between calls, so two
// builds, or two variants of the loop, are compared on the same inputs.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core_clock.hpp"
#include "slosh/api/job.hpp"
#include "slosh/core/accelerogram.hpp"
#include "slosh/core/isa.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/sph.hpp"
#include "sph/internal.hpp"

namespace {

using namespace slosh;

struct Options {
  std::string preset = "paper";
  double warm = 1.0;  // s of sloshing before the passes are timed
  int calls = 200;
  int repeat = 15;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "bench_pass: %s\n"
               "usage: bench_pass [--preset paper|fast|accurate] [--warm S] [--calls N] "
               "[--repeat N]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + a).c_str());
    const char* v = argv[++i];
    char* end = nullptr;
    if (a == "--preset") {
      o.preset = v;
      continue;
    }
    const double x = std::strtod(v, &end);
    if (end == v || *end != '\0') usage((a + ": not a number: " + v).c_str());
    if (a == "--warm" && x >= 0.0)
      o.warm = x;
    else if (a == "--calls" && x >= 1.0)
      o.calls = int(x);
    else if (a == "--repeat" && x >= 1.0)
      o.repeat = int(x);
    else
      usage((a + ": unknown option or out of range").c_str());
  }
  return o;
}

const char* name(core::sph::Pass pass) {
  switch (pass) {
    case core::sph::Pass::kFused:
      return "fused";
    case core::sph::Pass::kGradient:
      return "gradient";
    case core::sph::Pass::kContinuity:
      return "continuity";
    case core::sph::Pass::kForce:
      return "force";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const auto numerics = api::preset_numerics(o.preset);
  if (!numerics) usage(("--preset: unknown preset " + o.preset).c_str());
  core::TankSpec tank;
  tank.length = 0.4;
  tank.height = 0.4;
  tank.fill_height = 0.1;
  const core::SimParams p = core::derive_params(tank, core::FluidSpec{}, *numerics);
  // the warm-up on the portable path, the passes on the widest the machine has: a variant of
  // the vector paths is timed on the same state as the build it is compared with
  const core::Isa widest = core::current_isa();
  core::set_isa(core::Isa::kBaseline);
  core::SimState s = core::make_initial_state(p);
  const core::StepStatus settled = core::settle(p, s);
  if (!settled.ok) {
    std::fprintf(stderr, "bench_pass: %s\n", settled.reason.c_str());
    return 1;
  }
  const double pi = std::acos(-1.0);
  while (s.time < o.warm) {
    const core::GroundAccel a{0.5 * std::sin(2.0 * pi * s.time), 0.0};
    const core::StepStatus st = core::step(p, s, a);
    if (!st.ok) {
      std::fprintf(stderr, "bench_pass: %s\n", st.reason.c_str());
      return 1;
    }
  }
  core::set_isa(widest);
  const core::GroundAccel a_g{0.5 * std::sin(2.0 * pi * s.time), 0.0};
  core::refresh_neighbours(p, s);
  core::sph::gather(p, s, &a_g);
  core::sph::PairJob job = core::sph::pair_job(p, s, a_g);
  std::vector<double> ax(p.particles), ay(p.particles), ar(p.particles);
  job.ax = ax.data();
  job.ay = ay.data();
  job.ar = ar.data();
  const core::NeighbourLists& nl = s.neighbours;
  const int groups = nl.chunk_start[core::NeighbourLists::kChunks];
  const long entries = nl.group_start[groups];
  const double blocks = double(entries) / core::sph::kGroupLanes;
  const std::int64_t pairs = core::pairs_within_support(p, s);
  // what the entries hold beyond the pairs within h: the skin's pairs, each row's padding to a
  // whole number of a row's lanes, and the shorter row's padding to its partner's length
  long within_reach = 0, row_padded = 0;
  for (int part = 0; part < 2; ++part)
    for (int r = 0; r < nl.part_rows[part]; ++r) {
      const int b0 = nl.row_begin[part][r], b1 = nl.row_begin[part][r + 1];
      within_reach +=
          std::count_if(nl.row_scratch[part].begin() + b0, nl.row_scratch[part].begin() + b1,
                        [&nl](int e) { return e != 4 * nl.pad_index; });
      row_padded += b1 - b0;  // (a row is padded to whole lanes as it is built)
    }

  std::vector<core::sph::Pass> passes;
  if (p.numerics.integrator == core::Integrator::kAdamsBashforth4) {
    passes = {core::sph::Pass::kFused};
  } else {
    passes = {core::sph::Pass::kGradient, core::sph::Pass::kContinuity, core::sph::Pass::kForce};
  }
  // each repeat measures the clock beside its passes (a shared machine's clock moves between
  // seconds), and gives each pass a time and a count of cycles at that clock
  std::vector<std::vector<double>> ns(passes.size()), cycles(passes.size());
  std::vector<double> clocks;
  double sink = 0.0;
  for (int r = 0; r < o.repeat; ++r) {
    const double ghz = bench::core_clock_round_ghz(20000000);
    clocks.push_back(ghz);
    for (std::size_t k = 0; k < passes.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int c = 0; c < o.calls; ++c) sink += core::sph::pair_groups(job, passes[k], 0, groups);
      const auto t1 = std::chrono::steady_clock::now();
      ns[k].push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / o.calls);
      cycles[k].push_back(ns[k].back() * ghz / blocks);
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double ghz = median(clocks);
  std::printf(
      "preset %s, %d particles, %s, %d groups, %ld list entries (%.0f blocks of %d), "
      "%lld pairs within h, core clock %.2f GHz (median)\n",
      o.preset.c_str(), p.particles, core::to_string(core::current_isa()), groups, entries, blocks,
      core::sph::kGroupLanes, static_cast<long long>(pairs), ghz);
  std::printf(
      "entries: %.1f %% pairs within h, %.1f %% more within h + skin, %.1f %% padding "
      "of rows to %d lanes, %.1f %% of the shorter row of a group to the longer\n",
      100.0 * double(pairs) / double(entries),
      100.0 * double(within_reach - pairs) / double(entries),
      100.0 * double(row_padded - within_reach) / double(entries), core::sph::kLanes,
      100.0 * double(entries - row_padded) / double(entries));
  std::printf("%-11s %12s %18s %22s\n", "pass", "us per pass", "cycles per block",
              "kernel evaluations/s");
  for (std::size_t k = 0; k < passes.size(); ++k) {
    const double med = median(ns[k]);
    std::printf("%-11s %12.2f %18.2f %22.3e\n", name(passes[k]), med / 1000.0, median(cycles[k]),
                double(pairs) / (med * 1e-9));
  }
  // the passes' wall forces, summed, so that the calls are not optimised away
  std::fprintf(stderr, "(checksum %.17g)\n", sink);
  return 0;
}
