#pragma once
// The hand calculation a screener sets beside a simulation: Housner (1963) / ACI 350.3 masses,
// heights and convective period of a rigid rectangular tank, the exact first mode of linear
// theory, sloshing-height estimates from the record's 0.5%-damped spectrum, and the freeboard
// check (THEORY.md sections 1.3, 2, 3.1).

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/params.hpp"

namespace slosh::core {

/// Code-type figures for one tank and record. Masses are for the whole tank (breadth included).
struct CodeCheck {
  // ACI 350.3-06 / Housner (THEORY.md 3.1), H_L the fill depth
  double mass = 0.0;                // kg, rho L B H_L
  double impulsive_mass = 0.0;      // kg, W_i/W = tanh(0.866 L/H_L) / (0.866 L/H_L)
  double convective_mass = 0.0;     // kg, W_c/W = 0.264 (L/H_L) tanh(3.16 H_L/L)
  double impulsive_height = 0.0;    // m, EBP: 0.5 - 0.09375 L/H_L (L/H_L < 1.333), else 0.375
  double convective_height = 0.0;   // m, EBP: 1 - (cosh x - 1)/(x sinh x), x = 3.16 H_L/L
  double impulsive_height_ibp = 0.0;   // m, (0.866 L/H_L)/(2 tanh(0.866 L/H_L)) - 1/8
  double convective_height_ibp = 0.0;  // m, 1 - (cosh x - 2.01)/(x sinh x)
  double convective_period = 0.0;   // s, T_c = 2 pi sqrt(L) / sqrt(3.16 g tanh(3.16 H_L/L))
  double convective_stiffness = 0.0;  // N/m, K_c = m_c (2 pi / T_c)^2
  // exact linear theory (THEORY.md 1.2-1.3)
  double first_mode_period = 0.0;   // s, 2 pi / omega_1
  // the record's 0.5%-damped pseudo-spectral accelerations
  double sa_first_mode = 0.0;       // g, S_a(T_1)
  double sa_convective = 0.0;       // g, S_a(T_c)
  // sloshing heights at the wall
  double sloshing_height_first_mode = 0.0;  // m, exact first mode: 4L/pi^2 S_a(T_1)/g
  double sloshing_height_aci = 0.0;         // m, ACI 350.3: (L/2) S_a(T_c)/g
  double freeboard = 0.0;                   // m, tank height minus fill
  bool freeboard_ok = false;                // sloshing_height_aci < freeboard
};

/// Computes the code check for a tank and a (scaled, windowed) record, with the 0.5% convective
/// damping of the codes (THEORY.md section 4).
CodeCheck code_check(const TankSpec& tank, const FluidSpec& fluid, const Accelerogram& record);

}  // namespace slosh::core
