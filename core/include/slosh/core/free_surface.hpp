#pragma once
// Free-surface measurement on an SPH state: wave gauges and the snapshot outline. Measuring
// reads particle positions and densities into a grid of its own and never touches the state a
// run steps, so a run's trajectory does not depend on what is measured or how often.

#include <vector>

#include "slosh/core/params.hpp"
#include "slosh/core/result.hpp"

namespace slosh::core {

/// The particles as the gauges see them: the fluid particles and their mirror images across
/// the walls (seed eq. 14; corner images with numerics.corner_ghosts) within the support h of
/// a wall, in a cell-linked list of edge h. Only positions and densities are kept.
struct MeasureGrid {
  std::vector<double> x, y;    // m, fluid particles then mirror images, in cell order
  std::vector<double> rho;     // kg/m^3, density of each (an image carries its source's)
  double cell_size = 0.0;      // m, = h
  int ncx = 0, ncy = 0;        // cells along x and y, covering [-h, L + h] x [-h, H + h]
  std::vector<int> cell_start; // ncx * ncy + 1 offsets into the arrays above
  std::vector<int> cell_of;    // scratch: cell of each unsorted entry
  std::vector<double> ux, uy, urho;  // scratch: unsorted entries
};

/// Rebuilds `grid` for the params.particles fluid particles at (x[i], y[i]) with densities
/// rho[i]; reuses the grid's buffers, so a grid rebuilt for the same run stops allocating.
void build_measure_grid(const SimParams& params, const double* x, const double* y,
                        const double* rho, MeasureGrid& grid);

/// Kernel-interpolated fluid fraction phi(x, y) = sum_j (m_j / rho_j) W(|x - x_j|) over fluid
/// particles and images: about 1 inside the liquid, 1/2 on the free surface, 0 in the air.
double fluid_fraction(const SimParams& params, const MeasureGrid& grid, double x, double y);

/// Kernel-smoothed mass density rho~(x, y) = sum_j m_j W(|x - x_j|), kg/m^3.
double smoothed_density(const SimParams& params, const MeasureGrid& grid, double x, double y);

/// Elevation of the free surface above the still level at a gauge x (m): the lowest height
/// above the bottom at which the fluid fraction falls below 1/2, located by a scan of step dy/2
/// refined by bisection. Splashes above the connected liquid are ignored.
double probe_elevation(const SimParams& params, const MeasureGrid& grid, double x);

/// Free-surface polyline from the left to the right wall (seed eq. 19): on each of nx + 1
/// columns, the height where the Laplacian of the smoothed density crosses zero from below
/// within the band |lap| > delta (normalised by rho0 / h^2) that the surface produces.
std::vector<Vec2> surface_outline(const SimParams& params, const MeasureGrid& grid,
                                  double delta = 0.05);

}  // namespace slosh::core
