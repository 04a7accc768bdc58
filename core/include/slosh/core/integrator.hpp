#pragma once
// Time integrators of the SPH equations, one type each (core/src/sph/ab4_crank_nicolson.cpp,
// core/src/sph/symplectic.cpp). The run loop asks the integrator of a job for its step and
// advances with it; it never asks which integrator it is. A new integrator is one new file
// and one row in integrator_for() (core/src/sph/integrator.cpp).

#include "slosh/core/params.hpp"
#include "slosh/core/sph.hpp"

namespace slosh::core {

/// An integrator: its time-step rule, its step and its own data. The integrator objects are
/// stateless; what one carries from one step to the next (the Adams-Bashforth history, the
/// rates of the current state) is its alternative of the state's IntegratorData, so that a
/// state is a value that can be copied or restarted.
class TimeIntegrator {
 public:
  virtual ~TimeIntegrator() = default;
  /// Its name in job documents: "ab4", "symplectic".
  virtual const char* name() const = 0;
  /// The Courant number C of its acoustic criterion, dt <= C h / (c0 + v_max), h the support
  /// radius: its measured stability limit with a margin (docs/stability.md).
  virtual double courant() const = 0;
  /// Whether its step varies during a run (then output samples fall within steps and are
  /// interpolated; with a fixed step they fall on step ends).
  virtual bool variable_step(const SimParams& params) const = 0;
  /// The next step (s) from the state, `left` seconds before the end of the record (left > 0).
  /// A step below 1e-3 params.dt means the flow has become too violent for the criteria.
  virtual double step_size(const SimParams& params, const SimState& state, double left) const = 0;
  /// Gives the state this integrator's own data, sized for params.particles and empty, unless
  /// it holds them already (advance() does so too, before its first step).
  virtual void prepare(const SimParams& params, SimState& state) const = 0;
  /// Advances the state by dt under the ground acceleration a_start (m/s^2) at the start of
  /// the step and a_end at its end, with the end-of-step checks of step() (sph.hpp).
  virtual StepStatus advance(const SimParams& params, SimState& state, double dt,
                             GroundAccel a_start, GroundAccel a_end) const = 0;
};

/// The integrator of a kind: the one place that maps an Integrator to its type.
const TimeIntegrator& integrator_for(Integrator kind);

}  // namespace slosh::core
