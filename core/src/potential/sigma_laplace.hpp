#pragma once
// Laplace's equation on the sigma-transformed liquid domain (internal to slosh_core), after
// Frandsen (2004, J. Comput. Phys. 196, 53-87, section 3). With z measured from the still
// surface (bottom z = -h), sigma = (z + h) / D, D(x, t) = h + eta(x, t), the potential
// phi(x, z) = f(x, sigma) satisfies
//   f_xx + 2 s_x f_xs + (s_x^2 + 1/D^2) f_ss + s_xx f_s = 0,
//   s_x = -sigma eta_x / D,  s_xx = sigma (2 eta_x^2 - D eta_xx) / D^2,
// on the fixed rectangle 0 <= x <= L, 0 <= sigma <= 1, with f = Phi (the surface potential) at
// sigma = 1, f_s = 0 at the bottom (phi_z = 0) and phi_x = f_x + s_x f_s = 0 at the walls. The
// walls take the even reflection of every field about them (eta_x = 0 and s_x = 0 there, so the
// wall condition is f_x = 0), the bottom the even reflection in sigma; both are imposed with
// ghost nodes folded onto their mirror images, which keeps the central differences second order
// up to the boundary. All derivatives are second-order central differences on the uniform
// (x, sigma) grid.
//
// The unknowns are numbered column by column (u = i ny + j), so the 9-point stencil reaches at
// most ny + 1 places to either side of the diagonal: the matrix is banded, and a band LU
// factorisation (Golub & Van Loan 2013, Matrix Computations, 4th ed., algorithm 4.3.1) costs
// (nx + 1) ny (ny + 1)^2 operations, against the fill-in of a general sparse LU. It does not
// pivot: the operator is the Laplacian plus the terms of the map, whose diagonal dominates at
// the slopes the model accepts (PotentialLimits::kMaxSlope); a zero or non-finite pivot is
// reported as a failed factorisation.

#include <vector>

namespace slosh::core::potential {

class SigmaLaplace {
 public:
  // nx cells along x (nx + 1 nodes), ny cells in sigma (unknowns at j = 0..ny-1, the surface
  // j = ny given), dx in m. The matrix pattern is built and analysed once here.
  SigmaLaplace(int nx, int ny, double dx);

  // Assembles and factorises the operator for the surface eta (m, nx + 1 nodes) over the still
  // depth h (m). False when the factorisation fails.
  bool factorize(const std::vector<double>& eta, double h);

  // Solves for the potential with surface values phi_s (nx + 1); the whole field, nodes (i, j)
  // at i * (ny + 1) + j, j = ny being phi_s itself, is written to field.
  void solve(const std::vector<double>& phi_s, std::vector<double>& field);

  // d phi / d z at the surface node i of a field (one-sided second order in sigma) (1/s * m).
  double phi_z_surface(const std::vector<double>& field, int i) const;
  // d phi / d z and d phi / d x at node (i, j) of a field, central in the interior, with the
  // reflections at the walls and the bottom, one-sided second order at the surface.
  double phi_z(const std::vector<double>& field, int i, int j) const;
  double phi_x(const std::vector<double>& field, int i, int j) const;

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double dsigma() const { return ds_; }
  // the depth D = h + eta and the surface slope eta_x of the last factorisation, per node
  const std::vector<double>& depth() const { return depth_; }
  const std::vector<double>& slope() const { return eta_x_; }

 private:
  int fold_i(int i) const { return i < 0 ? -i : (i > nx_ ? 2 * nx_ - i : i); }
  int unknown(int i, int j) const { return i * ny_ + j; }

  int nx_, ny_;
  double dx_, ds_;
  int n_ = 0;      // unknowns
  int band_ = 0;   // ny + 1: sub- and super-diagonals
  int width_ = 0;  // 2 band + 1
  // the band, row u holding columns u - band .. u + band at u * width + (c - u + band); after
  // factorize() its L (unit diagonal, below) and U factors in place
  std::vector<double> a_;
  // for stencil entry k (0..8) of unknown u: the index in a_, or -1 when the entry
  // lies on the surface (then surface_node_ says which node, and the coefficient goes to the
  // right-hand side)
  std::vector<int> slot_;
  std::vector<int> surface_node_;
  std::vector<double> coef_;  // the 9 coefficients per unknown of the last assembly
  std::vector<double> depth_, eta_x_, eta_xx_;  // m, 1, 1/m
  std::vector<double> x_;  // right-hand side, then solution
};

}  // namespace slosh::core::potential
