#pragma once
// Specifications of a sloshing job (tank, fluid, numerics) and the parameters derived from them
// once, before a run. Units are SI throughout; x is measured from the left wall, y from the bottom.

#include <string>

namespace slosh::core {

/// Smoothing kernel of the SPH approximation.
enum class KernelType {
  kSpiky,  // W = alpha (h - r)^3, alpha = 10/(pi h^5) in 2-D (seed eq. 4; Desbrun & Gascuel 1996)
  // W = 7/(pi h^2) (1 - q)^4 (1 + 4q), q = r/h < 1 (Wendland 1995), in the pair forces and the
  // continuity equation; not in the paper. Its positive Fourier transform rules out the pairing
  // instability (Dehnen & Aly 2012). A linear analysis of the square lattice under positive
  // pressure at beta = 2 finds no growing mode with it, where the spiky kernel has a zigzag
  // shear of alternate rows growing at about 43/s at the bottom of the paper tank; so a tank
  // at rest stays at rest (tests/core/test_sph.cpp). At beta = 2 its first sloshing mode is 8%
  // stiff (spiky: 4.5%); at beta = 4, 0.6% (spiky: 1.2%).
  kWendlandC2,
};

/// Time integrator of the SPH equations.
enum class Integrator {
  kAdamsBashforth4,  // AB4 for velocity and density, Crank-Nicolson for position (seed eqs. 16-18)
  // Kick-drift-kick Stormer-Verlet (Verlet 1967; Hairer, Lubich & Wanner 2003), not in the
  // paper: a half kick of the velocity with the rates at t_n, a drift of the positions and of
  // the density (continuity makes it a function of the positions: the trapezoidal rule of the
  // continuity rate along the drift, with the half-step velocity), then the second half kick with
  // the rates at t_n+1. Second order, symplectic for the conservative part of the forces, stable
  // to 4-5 times AB4's step (docs/stability.md), and self-starting, so the step may change from
  // one step to the next (step_symplectic() in sph.hpp).
  kSymplectic,
};

/// How the time step is chosen.
/// The form of the delta-SPH density diffusion term (numerics.density_diffusion > 0).
enum class DiffusionForm {
  // psi_ab = 2 (rho_b - rho_a) r_ab / r^2 over every pair, ghosts included (Molteni &
  // Colagrossi 2009). At rest it diffuses the hydrostatic density gradient itself, so the
  // liquid column slowly loses its stratification.
  kMolteniColagrossi,
  // psi_ab = 2 ((rho_b - rho_a) - (rho_b^H - rho_a^H)) r_ab / r^2 over fluid pairs only
  // (Fourtakas, Dominguez, Vacondio & Rogers 2019, Comput. Fluids 190; the "dynamic density"
  // idea of Antuono et al. 2010 without their renormalised gradient): the hydrostatic
  // difference, rho^H(y) = rho0 (1 + rho0 g (h_l - y) / B)^(1/gamma) expanded to second order
  // about a in a's own density and pressure (pair_forces.inc), is removed, so that the column
  // at rest is an equilibrium of the diffusion.
  kFourtakas,
};

enum class TimeStepMode {
  kFixed,  // numerics.dt throughout (the paper's 5e-5 s)
  // From the stability criteria (see time_step_limit() in sph.hpp): acoustic CFL, body force
  // and viscous diffusion, each with its own constant, times numerics.dt_safety. With AB4 (a
  // fixed-step multistep method) it is evaluated once, before the run, for the liquid at rest
  // and the record's peak acceleration; with kSymplectic at every step, for the current state.
  kAuto,
};

/// The rigid rectangular tank and its still liquid. The 2-D model uses length and heights; the
/// breadth only scales forces reported per tank instead of per metre.
struct TankSpec {
  double length = 0.4;       // m, inside length along the shaking direction x
  double breadth = 0.3;      // m, inside breadth normal to the shaking plane
  double height = 0.4;       // m, inside height up to the roof
  double fill_height = 0.1;  // m, still-liquid depth h_l
};

/// A Newtonian liquid.
struct FluidSpec {
  double density = 1000.0;  // kg/m^3, reference density rho_0
  double viscosity = 1e-3;  // Pa s, dynamic viscosity mu
};

/// Numerical choices of the SPH model. The defaults are the seed paper's ("paper" preset).
struct NumericsSpec {
  KernelType kernel = KernelType::kSpiky;
  Integrator integrator = Integrator::kAdamsBashforth4;
  int particles_x = 60;           // particles across the tank length (dx = L / particles_x)
  int particles_y = 0;            // particles across the fill depth; 0 = round(fill / dx)
  double beta = 2.0;              // h = beta * max(dx, dy) (seed section 2.1)
  double dt = 5e-5;               // s, fixed time step (seed section 3.3)
  TimeStepMode time_step = TimeStepMode::kFixed;
  double dt_safety = 1.0;         // factor applied to the kAuto step (<= 1 is more cautious)
  double gamma = 7.0;             // Tait exponent (seed eq. 13)
  double b_coefficient = 200.0;   // B = b_coefficient * rho0 * g * h_l / gamma (seed eq. 13)
  double restitution = 0.5;       // e of the bounce-back (seed eq. 15)
  double bounce_distance = 0.25;  // bounce-back range from a wall, in units of dx
  bool corner_ghosts = true;       // point-mirrored ghosts in the corners where two walls meet
  bool hydrostatic_ghosts = false; // ghost pressure corrected by the body force across the wall
                                   // (the paper copies the inner pressure, eq. 14)
  double density_diffusion = 0.0; // delta of the delta-SPH density diffusion (Molteni &
                                  // Colagrossi 2009); 0 = off, as in the paper
  DiffusionForm diffusion_form = DiffusionForm::kMolteniColagrossi;
  // With the automatic time step: the acoustic criterion uses the largest local sound speed
  // c = c0 (rho / rho0)^((gamma - 1) / 2) (c0 (rho / rho0)^3 for gamma = 7; Monaghan 1994,
  // Marrone et al. 2011) of the last step, bounded by that of its largest density deviation,
  // instead of c0. Off in the paper (a fixed step).
  bool local_sound_speed = false;
  double artificial_viscosity = 0.0; // alpha of Monaghan's (1992) artificial viscosity; 0 = off,
                                     // as in the paper
  double max_density_deviation = 0.25;  // |rho/rho0 - 1| beyond which a run is diverged
  // Settling phase before the record starts (not in the paper, which starts from the lattice):
  // the liquid is stepped at rest (a_g = 0) for settle_time, its velocities multiplied by
  // exp(-dt / settle_damping_time) after every step, the damped "dynamic relaxation" of Otter
  // (1966) and Underwood (1983). It removes the breathing of the initial non-equilibrium (0.5 s
  // suffices with kWendlandC2) and, with the spiky kernel, lets the lattice go through its
  // zigzag instability while damped (3 s at 30-90 particles across; not robust: at 120 across
  // the settled lattice yields again). Then velocities, the Adams-Bashforth history, time, step
  // count and diagnostics restart from zero. 0 = off, as in the paper.
  double settle_time = 0.0;          // s of settling; 0 = none
  double settle_damping_time = 0.1;  // s, e-folding time of the settling velocity damping
};

/// Everything a run needs, derived once from the specifications by derive_params(). Immutable
/// during a run; a step function reads it and never modifies it.
struct SimParams {
  TankSpec tank;
  FluidSpec fluid;
  NumericsSpec numerics;
  int nx = 0;            // particles along x
  int ny = 0;            // particles along y
  int particles = 0;     // nx * ny
  double dx = 0.0;       // m, initial spacing along x
  double dy = 0.0;       // m, initial spacing along y
  double h = 0.0;        // m, smoothing length = kernel support radius
  double mass = 0.0;     // kg per metre of breadth, particle mass rho0 dx dy
  double b_tait = 0.0;   // Pa, Tait stiffness B
  double c0 = 0.0;       // m/s, reference sound speed sqrt(gamma B / rho0)
  double dt = 0.0;       // s, time step: numerics.dt, or the kAuto step at rest (with AB4 the
                         // step of the whole run, with kSymplectic the largest allowed)
  double nu = 0.0;       // m^2/s, kinematic viscosity mu / rho0
  double bounce_range = 0.0;  // m, distance from a wall within which bounce-back acts
};

/// Derives the run parameters. Preconditions (checked by the API layer): positive dimensions,
/// 0 < fill_height < height, particles_x >= 4, dt > 0, beta > 0.
/// The time-step limits of the stability criteria, in s, with h the kernel support radius
/// (twice the smoothing length l of the classical forms):
///   acoustic (CFL)  dt_c = C h / (c0 + v_max)    C: the integrator's courant() (integrator.hpp)
///   body force      dt_f = kForce sqrt(h / f_max)  (Monaghan 1992: 0.25 sqrt(l / f))
///   viscous         dt_v = kViscous h^2 / nu       (Morris et al. 1997: 0.125 l^2 / nu)
/// v_max is the largest particle speed and f_max the largest acceleration magnitude per unit
/// mass.
struct TimeStepLimits {
  static constexpr double kForce = 0.17677669529663687;  // 0.25 / sqrt(2)
  static constexpr double kViscous = 0.03125;             // 0.125 / 4
  double acoustic = 0.0;
  double body_force = 0.0;
  double viscous = 0.0;
  double dt() const;  // the smallest of the three
};
TimeStepLimits time_step_limits(Integrator integrator, double h, double c0, double nu,
                                double max_speed, double max_acceleration);

/// With TimeStepMode::kAuto, peak_ground_acceleration (m/s^2, the record's largest |a_g|) enters
/// the body-force criterion of the step chosen before the run.
SimParams derive_params(const TankSpec& tank, const FluidSpec& fluid, const NumericsSpec& numerics,
                        double peak_ground_acceleration = 0.0);

const char* to_string(KernelType kernel);
const char* to_string(Integrator integrator);
const char* to_string(TimeStepMode mode);
const char* to_string(DiffusionForm form);

}  // namespace slosh::core
