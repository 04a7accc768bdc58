#pragma once
// The hand calculation a screener sets beside a simulation: Housner (1963) / ACI 350.3 masses,
// heights and convective period of a rigid rectangular tank, the exact first mode of linear
// theory, sloshing-height estimates from the record's 0.5%-damped spectrum, and the freeboard
// check (THEORY.md sections 1.3, 2, 3.1).

#include <string>
#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/result.hpp"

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

/// The ACI 350.3 pressure distribution at one side-wall gauge (Pa), per wall.
struct AciGaugePressure {
  std::string name;
  double at = 0.0;           // m above the bottom
  double hydrostatic = 0.0;  // Pa, rho g (H_L - y)
  double impulsive = 0.0;    // Pa, P_iy
  double convective = 0.0;   // Pa, P_cy
  double vertical = 0.0;     // Pa, p_vy = (a_v,peak / g) rho g (H_L - y)
  double combined = 0.0;     // Pa, sqrt(P_iy^2 + P_cy^2 + p_vy^2)
};

/// The ACI 350.3 load figures of a rigid tank per metre of breadth, elastic (importance factor
/// I = 1 and response modification R = 1, to set beside a simulation), from the record itself:
/// the impulsive mass moves with the ground (rigid tank, T_i = 0: S_a = PGA), the convective
/// one with S_a(T_c) of its 0.5 %-damped spectrum (THEORY.md 3.1). The clause numbers are those
/// recalled in THEORY.md 3.1 and 3.4, [R, unverified] there.
struct AciLoads {
  double impulsive_shear = 0.0;   // N/m, P_i = (W_i / B) PGA            (ACI 350.3-06 4.1.1)
  double convective_shear = 0.0;  // N/m, P_c = (W_c / B) S_a(T_c)       (4.1.1)
  double base_shear = 0.0;        // N/m, SRSS sqrt(P_i^2 + P_c^2)        (4.1.2)
  double moment_ebp = 0.0;        // N m/m, sqrt((P_i h_i)^2 + (P_c h_c)^2)     (4.2, EBP)
  double moment_ibp = 0.0;        // N m/m, sqrt((P_i h_i')^2 + (P_c h_c')^2)   (4.3, IBP)
  double vertical_accel_g = 0.0;  // g, the vertical record's peak (0 without one)
  std::vector<AciGaugePressure> gauges;  // at the side-wall pressure gauges   (5.3, 4.1.4)
  std::string clauses;            // what each figure rests on
};

/// The ACI 350.3 loads for a tank, its code check, the (scaled, windowed) horizontal record,
/// the vertical record or null, and the pressure gauges (those on the side walls get the
/// distributions). The wall distributions are Housner's linear ones, P_y = (P / 2)
/// [4 H_L - 6 h - (6 H_L - 12 h) y / H_L] / H_L^2 per wall for P_i with h_i and P_c with h_c
/// (they integrate to P/2 and act at h), zero above the liquid.
AciLoads aci_loads(const TankSpec& tank, const FluidSpec& fluid, const CodeCheck& check,
                   const Accelerogram& record, const Accelerogram* vertical,
                   const std::vector<PressureProbe>& gauges);

}  // namespace slosh::core
