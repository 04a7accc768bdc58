#pragma once
// Wall pressure and the design loads measured on an SPH state (docs/loads.md): the pressure at
// wall gauges, the pressure profile along each wall, the overturning moments about the centre
// line of the bottom and the roof force. Measuring reads the particles and never touches the
// state a run steps, so a run's trajectory does not depend on what is measured.

#include <vector>

#include "slosh/core/params.hpp"
#include "slosh/core/result.hpp"

namespace slosh::core {

/// The loads of the liquid on the tank at one instant, per metre of breadth. Moments are about
/// the centre line of the bottom (L/2, 0), counter-clockwise positive (x right, y up).
struct WallLoads {
  double moment_left = 0.0;    // N m/m, of the left wall's pressure: +integral p y dy
  double moment_right = 0.0;   // N m/m, of the right wall's pressure: -integral p y dy
  double moment_bottom = 0.0;  // N m/m, of the bottom's pressure: -integral p (x - L/2) dx
  double moment_ebp = 0.0;     // N m/m, left + right (ACI 350.3 EBP: walls only)
  double moment_ibp = 0.0;     // N m/m, left + right + bottom (ACI 350.3 IBP)
  double roof_force = 0.0;     // N/m, integral of the roof's pressure, upward positive
};

/// The wall pressure of an SPH state, one type (docs/loads.md). The pressure at a point r_w of
/// a wall is the Shepard (kernel-normalised) average of the fluid particles' pressures carried
/// hydrostatically to that point,
///   p(r_w) = sum_j V_j W_j [p_j + rho_j f . (r_w - r_j)] / sum_j V_j W_j,
/// with V_j = m / rho_j, W_j the Wendland C2 kernel of support h at |r_w - r_j| (and at the
/// particle's mirror images across the two walls that meet this one, so that a point near a
/// corner sees a whole half-support), and f = (-a_x, -(g + a_y)) the body force of the tank
/// frame: exact for any weights in hydrostatic equilibrium under a uniform body force, tilted
/// or not. A point is wet when sum_j V_j W_j >= 1/4 (the fluid fraction 1/2 of the free-surface
/// gauges, fluid_fraction(), counting the mirror images across this wall); a dry point reads 0.
/// The profile of each wall is sampled at the midpoints of cells of about min(dx, dy), and
/// the loads are its midpoint-rule integrals.
class WallPressureMeter {
 public:
  /// For the tank and kernel support of params and the given gauges (walls and positions
  /// already validated). Allocates every buffer; measure() does not allocate.
  WallPressureMeter(const SimParams& params, std::vector<PressureProbe> probes);

  /// Measures the state of params.particles particles (positions m, densities kg/m^3,
  /// pressures Pa) under the tank-frame body force (fx, fy) in m/s^2.
  void measure(const double* x, const double* y, const double* rho, const double* p, double fx,
               double fy);

  /// Pa, the gauges' pressures at the last measure(), in the order given.
  const std::vector<double>& probe_pressure() const { return probe_pressure_; }
  /// The loads at the last measure().
  const WallLoads& loads() const { return loads_; }
  /// Pa, the profile along a wall at the last measure(): the value at the cell midpoints
  /// profile_at(w)[k] at s = (k + 1/2) profile_step(w) along it (height on a side wall,
  /// distance from the left wall on the bottom and roof).
  const std::vector<double>& profile(Wall wall) const { return walls_[int(wall)].pressure; }
  double profile_step(Wall wall) const { return walls_[int(wall)].ds; }

 private:
  struct Band {           // one wall: its profile and the particles within h of it
    double length = 0.0;  // m, along the wall
    double ds = 0.0;      // m, profile cell
    std::vector<double> pressure;  // Pa, per cell
    std::vector<int> near;         // particles within h (indices)
    int count = 0;                 // entries of near in use
    // the images near the wall (wall_profile.hpp): along-wall position (m), squared distance
    // from it (m^2), volume (m^2) and carried pressure c0 + c1 s (Pa, Pa/m), as found and
    // their bins, then sorted by bin
    int reach_cells = 0;  // floor(h / ds + 1/2): the cells of a cell's images either side
    int bins = 0;         // the cells' and reach_cells + 1 beyond each end
    std::vector<int> bin_start, image_bin;
    std::vector<double> image_s, image_d2, image_v, image_c0, image_c1;
    std::vector<double> sorted_s, sorted_d2, sorted_v, sorted_c0, sorted_c1;
  };
  // The wall point at s along a wall, in tank coordinates (m).
  void wall_point(Wall wall, double s, double& xw, double& yw) const;
  // The Shepard pressure at s along a wall from its band (Pa; 0 when dry).
  double point_pressure(Wall wall, double s, const double* x, const double* y, const double* rho,
                        const double* p, double fx, double fy) const;

  double length_ = 0.0, height_ = 0.0, h_ = 0.0, mass_ = 0.0;
  int particles_ = 0;
  std::vector<PressureProbe> probes_;
  std::vector<double> probe_pressure_;
  Band walls_[4];
  WallLoads loads_;
};

}  // namespace slosh::core
