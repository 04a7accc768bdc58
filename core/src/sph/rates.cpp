// The rate passes: the pair loop over the neighbour list (pair_forces.hpp), on one or two
// threads, and the body force.

#include "slosh/core/accelerogram.hpp"
#include "sph/internal.hpp"
#include "sph/walls.hpp"
#include "sph/worker.hpp"

namespace slosh::core {
namespace sph {

PairJob pair_job(const SimParams& p, SimState& s, GroundAccel a_g) {
  NeighbourLists& nl = s.neighbours;
  PairJob job{nl.kin.data(),        nl.mat.data(),     nl.group_start.data(),
              nl.group_rows.data(), nl.entries.data(), nl.kept_fac.data(),
              nl.kept_w.data()};
  job.body_x = -a_g.x;
  job.body_y = -(kGravity + a_g.y);
  job.fluid_rows = p.particles;
  job.kernel = p.numerics.kernel;
  job.h = p.h;
  job.mass = p.mass;
  job.viscosity = p.fluid.viscosity;
  job.diffusion = p.numerics.density_diffusion;
  job.hydrostatic_diffusion = p.numerics.diffusion_form == DiffusionForm::kFourtakas ? 1.0 : 0.0;
  job.gamma = p.numerics.gamma;
  job.rho0 = p.fluid.density;
  job.gravity_over_gamma = (kGravity + a_g.y) / p.numerics.gamma;
  job.b_tait = p.b_tait;
  job.artificial = p.numerics.artificial_viscosity;
  job.c0 = p.c0;
  return job;
}

template <Pass kPass>
void run_pass(const SimParams& p, SimState& s, GroundAccel a_g, double* du_out, double* dv_out,
              double* drho_out) {
  static_assert(NeighbourLists::kChunks == 2);
  NeighbourLists& nl = s.neighbours;
  constexpr bool kDensity = kPass != Pass::kForce;
  constexpr bool kMomentum = kPass == Pass::kFused || kPass == Pass::kForce;
  sph::PairJob job = pair_job(p, s, a_g);
  job.ax = kMomentum ? du_out : nullptr;
  job.ay = kMomentum ? dv_out : nullptr;
  job.ar = kDensity ? drho_out : nullptr;
  // the groups in two fixed chunks (split at the rebuild), the second on the helper thread when
  // there is one; each group writes only its own rows' sums, and the two wall forces are added in
  // chunk order, so the result does not depend on the number of threads
  struct Chunk1 {
    const sph::PairJob& job;
    int begin, end;
    double wall = 0.0;
  } chunk1{job, nl.chunk_start[1], nl.chunk_start[2]};
  auto run_chunk1 = [](void* c) {
    auto* part = static_cast<Chunk1*>(c);
    part->wall = sph::pair_groups(part->job, kPass, part->begin, part->end);
  };
  PairWorker* const worker = s.worker.get();
  if (worker) worker->start(run_chunk1, &chunk1);
  const double wall0 = sph::pair_groups(job, kPass, nl.chunk_start[0], nl.chunk_start[1]);
  if (worker) worker->wait();
  else run_chunk1(&chunk1);
  if constexpr (kPass == Pass::kGradient) nl.kept_valid = true;
  if constexpr (kMomentum) s.diagnostics.wall_force = wall0 + chunk1.wall;
}

template void run_pass<Pass::kFused>(const SimParams&, SimState&, GroundAccel, double*, double*, double*);
template void run_pass<Pass::kGradient>(const SimParams&, SimState&, GroundAccel, double*, double*, double*);
template void run_pass<Pass::kContinuity>(const SimParams&, SimState&, GroundAccel, double*, double*, double*);
template void run_pass<Pass::kForce>(const SimParams&, SimState&, GroundAccel, double*, double*, double*);

}  // namespace sph

void compute_rates(const SimParams& p, SimState& s, GroundAccel a_g, ParticleRates& rates) {
  rates.resize(p.particles);
  sph::MirroredGhosts::gather_pressure(p, s, a_g);
  sph::run_pass<sph::Pass::kFused>(p, s, a_g, rates.du.data(), rates.dv.data(),
                                   rates.drho.data());
}

}  // namespace slosh::core
