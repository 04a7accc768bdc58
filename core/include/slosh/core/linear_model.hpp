#pragma once
// Linear potential-flow sloshing of a rigid rectangular tank (THEORY.md section 1): modal
// superposition of the antisymmetric modes n = 1, 3, 5, ... excited by horizontal base motion.

#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/result.hpp"

namespace slosh::core {

/// Settings of the linear modal model.
struct LinearSpec {
  double damping_ratio = 0.005;  // modal damping ratio zeta, the same for every mode
  int modes = 25;                // antisymmetric modes summed: n = 1, 3, ..., 2*modes - 1
};

/// One sloshing mode: k_n = n pi / L, omega_n^2 = g k_n tanh(k_n h) (THEORY.md 1.2) and the
/// participation factor P_n = 4 tanh(k_n h) / (n pi) (THEORY.md 1.3).
struct SloshMode {
  int n = 1;
  double k = 0.0;       // 1/m
  double omega = 0.0;   // rad/s
  double participation = 0.0;
};

/// The first `count` antisymmetric modes (n = 1, 3, ...) of a tank with length L and depth h.
std::vector<SloshMode> antisymmetric_modes(double length, double depth, int count);

/// Natural circular frequency of mode n (rad/s), any n >= 1.
double sloshing_omega(double length, double depth, int n);

/// Runs the linear model on a record: each mode's oscillator beta_n'' + 2 zeta omega_n beta_n'
/// + omega_n^2 beta_n = P_n a_g(t) is advanced exactly for a piecewise-linear a_g (the
/// Nigam & Jennings 1969 idea) between the record's samples and the output times. Elevations
/// at the probes are eta(x) = sum beta_n cos(k_n x) (x from the left wall), the force
/// F/B = rho [L h a_g - sum (2/k_n^2) beta_n''] (THEORY.md 1.4). Output times and peaks follow
/// OutputSpec like run_sph(); snapshots are not produced.
/// A vertical component of the motion adds the rigid pressure rho a_v (h - y) to the gauges
/// (THEORY.md 3.4) and nothing else: its moments vanish about the centre line, and the
/// parametric (Mathieu) sloshing it can drive is ignored, as the result's pressure_filter says.
RunResult run_linear(const TankSpec& tank, const FluidSpec& fluid, const LinearSpec& spec,
                     const GroundMotion& motion, const OutputSpec& output);

/// Free decay from the tilted surface eta_0(x) = -theta (x - L/2) with zero velocity
/// (THEORY.md 1.3, the Faltinsen 1978 cross-check): elevation at x (m from the left wall)
/// at time t (s) with damping ratio zeta, summing `modes` antisymmetric modes.
double linear_free_decay(double length, double depth, double theta, double zeta, int modes,
                         double x, double t);

/// Pseudo-spectral acceleration S_a = omega^2 max |x| (m/s^2) of the unit oscillator
/// x'' + 2 zeta omega x' + omega^2 x = a_g(t), omega = 2 pi / period, from rest, stepped exactly
/// between the record's samples (Nigam & Jennings 1969), over the record and 5 periods of free
/// vibration after it. Preconditions: period > 0, 0 <= zeta < 1.
double spectral_acceleration(const Accelerogram& record, double period, double zeta);

}  // namespace slosh::core
