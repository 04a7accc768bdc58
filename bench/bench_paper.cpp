// Benchmark of the paper case (seed section 3.3): the full El Centro record at 900 particles,
// then the same tank at 4x and 16x the particle count over a shorter span, so that the growth of
// the cost per step with N shows. Prints figures; asserts nothing (timing is not a test).
//
//   bench_paper [RECORD.AT2] [--duration S] [--scaled-duration S] [--repeat N] [--threads N]
//
// With --repeat the median wall time of the repeats is reported.
//
// Without a record it uses the project's synthetic record (40 s, PGA 0.2457 g).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/run.hpp"
#include "slosh/io/record_reader.hpp"

using namespace slosh;

namespace {

struct Figures {
  double wall = 0.0, us_per_step = 0.0, steps_per_s = 0.0, particle_steps_per_s = 0.0;
  std::int64_t steps = 0;
  int particles = 0;
  std::string status;
  double end_time = 0.0;
};

Figures run_case(const core::Accelerogram& record, int per_axis, int repeat, int threads) {
  core::TankSpec tank;  // the paper's tank
  core::FluidSpec fluid;
  core::NumericsSpec numerics;  // the paper's numerics
  numerics.particles_x = 60 * per_axis;
  numerics.dt = 5e-5 / per_axis;  // the same Courant number at every resolution
  const core::SimParams params = core::derive_params(tank, fluid, numerics);
  core::OutputSpec output;
  output.interval = 0.01;
  output.probes = {{"left", 0.01}, {"centre", 0.2}, {"right", 0.39}};
  std::vector<double> walls;
  Figures f;
  for (int r = 0; r < repeat; ++r) {
    core::RunControl control;
    control.threads = threads;
    const core::RunResult result = core::run_sph(params, record, output, control);
    walls.push_back(result.diagnostics.wall_seconds);
    f.steps = result.diagnostics.steps;
    f.status = core::to_string(result.status);
    f.end_time = result.end_time;
  }
  std::sort(walls.begin(), walls.end());
  f.wall = walls[walls.size() / 2];
  f.particles = params.particles;
  f.us_per_step = 1e6 * f.wall / double(f.steps);
  f.steps_per_s = double(f.steps) / f.wall;
  f.particle_steps_per_s = f.steps_per_s * f.particles;
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  std::string record_path;
  double duration = 40.0, scaled_duration = 1.0;
  int repeat = 1, threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--duration" && i + 1 < argc) duration = std::atof(argv[++i]);
    else if (a == "--scaled-duration" && i + 1 < argc) scaled_duration = std::atof(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--threads" && i + 1 < argc) threads = std::max(1, std::atoi(argv[++i]));
    else record_path = a;
  }
  core::Accelerogram record;
  if (!record_path.empty()) {
    try {
      record = io::parse_at2(io::read_text_file(record_path), record_path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_paper: %s\n", e.what());
      return 1;
    }
  } else {
    record = core::synthetic_accelerogram(40.0, 0.01, 0.2457 * core::kGravity);
  }
  const double pga = record.info().pga;
  const core::Accelerogram scaled = record.scaled(0.2457 * core::kGravity / pga);

  std::printf("# paper case: L = 0.4 m, h_l = 0.1 m, record %s scaled to 0.2457 g, %d thread(s)\n",
              record_path.empty() ? "synthetic" : record_path.c_str(), threads);
  std::printf("%-10s %9s %8s %10s %9s %11s %12s %18s  %s\n", "case", "particles", "span_s",
              "steps", "wall_s", "us/step", "steps/s", "particle-steps/s", "status");
  struct Case { const char* name; int per_axis; double span; };
  const Case cases[] = {{"paper", 1, duration}, {"4x", 2, scaled_duration}, {"16x", 4, scaled_duration}};
  double base_cost = 0.0;
  for (const Case& c : cases) {
    const Figures f = run_case(scaled.window(0.0, c.span), c.per_axis, repeat, threads);
    const double cost = f.us_per_step / f.particles;  // us per particle-step
    if (base_cost == 0.0) base_cost = cost;
    std::printf("%-10s %9d %8.2f %10lld %9.2f %11.2f %12.0f %18.3e  %s (t = %.2f s)  cost/particle x%.2f\n",
                c.name, f.particles, c.span, static_cast<long long>(f.steps), f.wall, f.us_per_step,
                f.steps_per_s, f.particle_steps_per_s, f.status.c_str(), f.end_time, cost / base_cost);
  }
  return 0;
}
