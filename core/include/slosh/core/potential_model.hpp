#pragma once
// Fully nonlinear potential-flow sloshing of a rigid rectangular tank in 2-D: inviscid,
// irrotational flow of the liquid in the tank frame with the exact kinematic and dynamic
// free-surface conditions and a single-valued surface eta(x, t). The method is the
// sigma-transformed finite-difference scheme of Frandsen (2004), "Sloshing motions in excited
// tanks", J. Comput. Phys. 196, 53-87: sigma = (z + h) / (h + eta) maps the liquid onto a fixed
// rectangle, Laplace's equation is solved there with second-order finite differences at every
// stage, and the free-surface conditions are integrated in time with classical RK4.

#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/result.hpp"
#include "slosh/core/run.hpp"

namespace slosh::core {

/// Settings of the potential-flow model. The defaults are those of the convergence study in
/// tests/core/test_potential_model.cpp (docs/potential.md).
struct PotentialSpec {
  int cells_x = 60;      // cells along the tank length (nodes x_i = i L / cells_x, i = 0..cells_x)
  int cells_y = 15;      // cells across the depth in sigma (sigma_j = j / cells_y)
  double cfl = 0.5;      // dt = cfl dx / sqrt(g h) when dt == 0 (potential_time_step())
  double dt = 0.0;       // s, the time step asked for; 0 = from cfl. Either is shortened so that
                         // a whole number of steps fills the output interval
  double damping_ratio = 0.0;  // first-mode damping ratio zeta_1 of the surface damping term
                               // (potential_damping_rate()); the API's default is the laminar
                               // estimate laminar_damping_ratio()
};

/// Where the model stops because potential flow with a single-valued surface stops there; the
/// run then ends with status kOutOfRange.
struct PotentialLimits {
  // |d eta / dx| above 1 (45 degrees): the steepest standing wave, Penney & Price's (1952,
  // Phil. Trans. R. Soc. A 244, 254-284) limiting form, has a 90-degree crest, i.e. slopes of 45
  // degrees on either side; a steeper surface is beyond any standing wave and on the way to
  // breaking or a jet, which a single-valued surface cannot follow.
  static constexpr double kMaxSlope = 1.0;
  // The normal pressure gradient at the surface, G_n = -(1/rho) dp/dn (n the outward normal;
  // g at rest), below 0: the liquid is accelerated away from the surface faster than gravity
  // holds it, the Rayleigh-Taylor instability of an accelerated surface (Taylor 1950, Proc. R.
  // Soc. A 201, 192-196); the crest of Penney & Price's limiting standing wave reaches exactly
  // G_n = 0 (its particles fall at g). Past it the surface overturns or throws a jet.
  static constexpr double kMinNormalGravity = 0.0;  // m/s^2
  // The local depth h + eta below 5 % of the still depth: the bottom is about to be uncovered,
  // and the sigma map's vertical spacing (h + eta) / cells_y collapses with it.
  static constexpr double kMinDepthFraction = 0.05;
  // The liquid reaching the roof: eta >= H - h anywhere (then impact, which potential flow with
  // a free surface everywhere cannot describe).
};

/// The time step from the criterion: dt = cfl dx / sqrt(g h). sqrt(g h) bounds the phase speed
/// sqrt(g tanh(k h) / k) of every gravity wave on the grid; at cfl <= 1 a surface disturbance
/// crosses at most one cell per step, and the highest grid mode, omega_max = sqrt(g k_max
/// tanh(k_max h)) with k_max = pi / dx, has omega_max dt <= cfl pi, within RK4's stability
/// interval |omega dt| <= 2 sqrt(2) on the imaginary axis for cfl <= 0.9. Units: s.
double potential_time_step(const TankSpec& tank, const PotentialSpec& spec);

/// The laminar boundary-layer damping ratio of the first mode of a 2-D tank (THEORY.md section
/// 4: bottom, the two end walls and the bulk; clean surface, no side walls):
///   zeta_1 = sqrt(nu / (2 w)) [k / sinh(2 k h) + (1/L)(1 - 2 k h / sinh(2 k h))] + 2 nu k^2 / w
/// with k = pi / L, w = omega_1, nu = mu / rho (m^2/s). 0.113 % for the paper's tank in water.
double laminar_damping_ratio(const TankSpec& tank, const FluidSpec& fluid);

/// The rate mu (1/s) of the damping term -mu (Phi - mean Phi) added to the dynamic condition
/// for a first-mode damping ratio zeta_1: mu = 2 zeta_1 omega_1. In linear theory each mode
/// then obeys beta'' + mu beta' + omega_n^2 beta = P_n a_g (eta_t = K Phi with K the
/// Dirichlet-to-Neumann operator, so eta_tt = -omega_n^2 eta - mu eta_t), the modal equation of
/// THEORY.md 1.3 with zeta_n = zeta_1 omega_1 / omega_n: exact for mode 1, and for the higher
/// modes the laminar estimate's own fall-off (0.057 % / 0.113 % for mode 3 against omega_1 /
/// omega_3 = 0.47 in the paper's tank). The term is a surface pressure rho mu (Phi - mean Phi)
/// that does negative work, the damping of Baker, Meiron & Orszag (1981, JFM 123) style
/// absorbing layers applied over the whole surface.
double potential_damping_rate(const TankSpec& tank, double damping_ratio);

/// An initial state other than rest: the surface elevation at the cells_x + 1 nodes (m) and the
/// surface potential Phi there (m^2/s; empty = 0). Used by free-oscillation studies.
struct PotentialStart {
  std::vector<double> eta;  // m, at x_i = i L / cells_x
  std::vector<double> phi;  // m^2/s, at the same nodes; empty = at rest
};

/// Runs the potential-flow model over the whole record (window it first): the tank-frame body
/// force -a_g(t) x enters the dynamic condition as a_g x, a vertical acceleration a_v(t)
/// (positive up, optional) as the effective gravity g + a_v. Outputs follow OutputSpec like
/// run_linear(): the elevation at each probe (linear interpolation between nodes), the base
/// shear from the Bernoulli wall pressures, the design loads from the same pressures (the wall
/// pressure gauges and the EBP and IBP moments, docs/loads.md; no roof load), the kinetic
/// energy, and at the snapshot times the surface outline (no particles). The run stops with kOutOfRange, reason and time, where
/// potential flow stops (PotentialLimits), with kDiverged on a non-finite state or a failed
/// factorisation, with kCancelled when control.cancel is set; the series then hold what was
/// computed until then. Preconditions: cells_x >= 4, cells_y >= 2, 0 < fill < height, and a
/// start, when given, with cells_x + 1 values.
RunResult run_potential(const TankSpec& tank, const FluidSpec& fluid, const PotentialSpec& spec,
                        const Accelerogram& record, const OutputSpec& output,
                        const RunControl& control = {}, const PotentialStart* start = nullptr,
                        const Accelerogram* vertical = nullptr);

}  // namespace slosh::core
