// The rate passes: the pair loop over the neighbour list (pair_forces.hpp), on one or two
// threads, and the body force.

#include "slosh/core/accelerogram.hpp"
#include "sph/internal.hpp"
#include "sph/walls.hpp"
#include "sph/worker.hpp"

namespace slosh::core {
namespace sph {

template <Pass kPass>
void run_pass(const SimParams& p, SimState& s, double a_g, double* du_out, double* dv_out,
              double* drho_out) {
  static_assert(SimState::kChunks == 2);
  const int n = p.particles, total = n + s.ghosts;
  constexpr bool kDensity = kPass != Pass::kForce;
  constexpr bool kMomentum = kPass == Pass::kFused || kPass == Pass::kForce;
  if constexpr (kMomentum) MirroredGhosts::gather_pressure(p, s, a_g);
  sph::PairJob job{s.kin.data(),  s.mat.data(),    s.neighbour_start.data(), s.neighbours.data(),
                   s.pair_fac.data(), s.pair_w.data(), s.sax.data(), s.say.data(), s.sdrho.data()};
  job.kernel = p.numerics.kernel;
  job.h = p.h;
  job.mass = p.mass;
  job.viscosity = p.fluid.viscosity;
  job.diffusion = p.numerics.density_diffusion;
  job.hydrostatic_diffusion = p.numerics.diffusion_form == DiffusionForm::kFourtakas ? 1.0 : 0.0;
  job.gamma = p.numerics.gamma;
  job.rho0 = p.fluid.density;
  job.gravity_over_gamma = kGravity / p.numerics.gamma;
  job.b_tait = p.b_tait;
  job.artificial = p.numerics.artificial_viscosity;
  job.c0 = p.c0;
  // the rows in two fixed chunks (split at the rebuild), the second on the helper thread when
  // there is one; each row writes only its own sums, and the two wall forces are added in
  // chunk order, so the result does not depend on the number of threads
  struct Chunk1 {
    const sph::PairJob& job;
    int begin, end;
    double wall = 0.0;
  } chunk1{job, s.chunk_start[1], s.chunk_start[2]};
  auto run_chunk1 = [](void* c) {
    auto* part = static_cast<Chunk1*>(c);
    part->wall = sph::pair_rows(part->job, kPass, part->begin, part->end);
  };
  PairWorker* const worker = s.worker.get();
  if (worker) worker->start(run_chunk1, &chunk1);
  const double wall0 = sph::pair_rows(job, kPass, s.chunk_start[0], s.chunk_start[1]);
  if (worker) worker->wait();
  else run_chunk1(&chunk1);
  if constexpr (kPass == Pass::kGradient) s.pair_cache_valid = true;
  if constexpr (kMomentum) s.wall_force = wall0 + chunk1.wall;
  // from sorted into fluid order, with the body force per unit mass in the tank frame
  // (inertial -a_g along x, gravity along -y)
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    if (k >= n) continue;
    if constexpr (kMomentum) {
      du_out[k] = s.sax[a] - a_g;
      dv_out[k] = s.say[a] - kGravity;
    }
    if constexpr (kDensity) drho_out[k] = s.sdrho[a];
  }
}


template void run_pass<Pass::kFused>(const SimParams&, SimState&, double, double*, double*, double*);
template void run_pass<Pass::kGradient>(const SimParams&, SimState&, double, double*, double*, double*);
template void run_pass<Pass::kContinuity>(const SimParams&, SimState&, double, double*, double*, double*);
template void run_pass<Pass::kForce>(const SimParams&, SimState&, double, double*, double*, double*);

}  // namespace sph

void compute_rates(const SimParams& p, SimState& s, double a_g, ParticleRates& rates) {
  rates.resize(p.particles);
  sph::run_pass<sph::Pass::kFused>(p, s, a_g, rates.du.data(), rates.dv.data(),
                                   rates.drho.data());
}

}  // namespace slosh::core
