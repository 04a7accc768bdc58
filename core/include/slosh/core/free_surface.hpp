#pragma once
// Free-surface measurement on an SPH state: wave gauges and the snapshot outline.

#include <vector>

#include "slosh/core/result.hpp"
#include "slosh/core/sph.hpp"

namespace slosh::core {

/// Kernel-interpolated fluid fraction phi(x, y) = sum_j (m_j / rho_j) W(|x - x_j|) over fluid
/// and ghost particles: about 1 inside the liquid, 1/2 on the free surface, 0 in the air.
/// Precondition: refresh_neighbours() was called for the current positions.
double fluid_fraction(const SimParams& params, const SimState& state, double x, double y);

/// Kernel-smoothed mass density rho~(x, y) = sum_j m_j W(|x - x_j|), kg/m^3.
/// Precondition: refresh_neighbours() was called for the current positions.
double smoothed_density(const SimParams& params, const SimState& state, double x, double y);

/// Elevation of the free surface above the still level at a gauge x (m): the lowest height
/// above the bottom at which the fluid fraction falls below 1/2, located by a scan of step dy/2
/// refined by bisection. Splashes above the connected liquid are ignored. Precondition:
/// refresh_neighbours() was called for the current positions.
double probe_elevation(const SimParams& params, const SimState& state, double x);

/// Free-surface polyline from the left to the right wall (seed eq. 19): on each of nx + 1
/// columns, the height where the Laplacian of the smoothed density crosses zero from below
/// within the band |lap| > delta (normalised by rho0 / h^2) that the surface produces.
/// Precondition: refresh_neighbours() was called for the current positions.
std::vector<Vec2> surface_outline(const SimParams& params, const SimState& state,
                                  double delta = 0.05);

}  // namespace slosh::core
