#pragma once
// Ensembles: the answer to a chaotic flow is a distribution. The members of an ensemble differ
// only by a perturbation of the initial particle positions of relative size 1e-6 of the spacing
// (make_initial_state(), sph.hpp); their peaks are summarised by EnsembleStats (result.hpp).

#include <cstdint>

#include "slosh/core/run.hpp"

namespace slosh::core {

/// An ensemble of SPH runs.
struct EnsembleSpec {
  int members = 8;         // 2..64 (kMaxMembers)
  std::uint64_t seed = 1;  // 0..2^53 - 1, so that it survives every JSON reader
};

constexpr int kMinMembers = 2;
constexpr int kMaxMembers = 64;
constexpr std::uint64_t kMaxEnsembleSeed = (std::uint64_t{1} << 53) - 1;

/// The perturbation seed of a member (RunControl::perturbation_seed): 0, the unperturbed
/// lattice, for member 0; seed * 64 + member otherwise, distinct for every (seed, member) with
/// member < 64 and never 0.
std::uint64_t member_perturbation_seed(std::uint64_t seed, int member);

/// Runs the members of an ensemble, control.threads of them at once (each with one pair-loop
/// thread), and returns member 0's result with RunResult::ensemble filled: every member's
/// peaks and series, and the statistics of the peaks over the members that succeeded. Member 0
/// alone takes snapshots. The result does not depend on control.threads. Progress reports the
/// share of the whole ensemble's simulated time. When a member diverges the others go on and
/// the result's status is kDiverged with that member's reason; a cancellation stops all.
/// Diagnostics are member 0's, except wall_seconds, the ensemble's wall time.
RunResult run_ensemble(const SimParams& params, const GroundMotion& motion,
                       const OutputSpec& output, const EnsembleSpec& ensemble,
                       const RunControl& control = {});

}  // namespace slosh::core
