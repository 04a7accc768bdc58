#pragma once
// The violent-regime cases of bench_ensemble and bench_converge as job documents: the paper's
// tank (0.4 x 0.4 m, 0.1 m of water, 0.3 m breadth) with gauges at 0.01 m and 0.39 m from the
// left wall, under a near-resonant sine or the paper's El Centro record; and the command-line
// helpers both programs share.

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace slosh::bench {

/// The items of a comma-separated list, empty items left out.
inline std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// The paper's tank with the two wall gauges ("left" at 0.01 m, "right" at 0.39 m), sampled
/// every 0.01 s, the base shear averaged over 0.01 s (the job's default for this tank at the
/// paper's stiffness, given here so that it stays the same for every scheme and stiffness:
/// the job's default scales with the acoustic time, docs/job.md), without excitation or
/// numerics.
inline nlohmann::json paper_tank_job() {
  using nlohmann::json;
  return {{"tank", {{"length", 0.4}, {"breadth", 0.3}, {"height", 0.4}, {"fill_height", 0.1}}},
          {"output", {{"interval", 0.01}, {"force_window", 0.01},
                      {"probes", json::array({{{"name", "left"}, {"x", 0.01}},
                                              {{"name", "right"}, {"x", 0.39}}})}}}};
}

/// The excitation amplitude sin(2 pi t) m/s^2 for `end` s (1 Hz, near the paper tank's first
/// mode at 1.13 Hz), sampled every 5 ms.
inline nlohmann::json sine_excitation(double amplitude, double end) {
  using nlohmann::json;
  const double dt = 0.005;
  json accel = json::array();
  for (int k = 0; k * dt <= end + 1e-12; ++k)
    accel.push_back(amplitude * std::sin(2.0 * M_PI * k * dt));
  return {{"record", {{"dt", dt}, {"accel", accel}, {"units", "m/s2"}}}};
}

/// I-ELC180 scaled to 0.2457 g (seed section 3.3), the whole record or its first `end` s
/// (end <= 0). Empty when the file cannot be read.
inline nlohmann::json elcentro_excitation(const std::string& record, double end) {
  if (!std::ifstream(record)) return nullptr;
  nlohmann::json e = {{"record", {{"path", record}}}, {"scale_to_pga", 0.2457}};
  if (end > 0) e["end"] = end;
  return e;
}

}  // namespace slosh::bench
