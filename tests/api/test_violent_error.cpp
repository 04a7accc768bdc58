// The fast preset's error in the violent regime (docs/accuracy.md section 9) is what this build
// gives: its 8-member ensemble on case (i) of docs/convergence.md, run here, against the row of
// docs/speed_violent.csv that the chart and the README state; and its ensemble on case (ii),
// roof impacts, against docs/preset_sine15_fast.json and the stiff reference of
// docs/convergence_sine15_b5000.json.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

// The row of a label in docs/speed_violent.csv, by column name; empty when absent.
std::map<std::string, std::string> violent_row(const std::string& label) {
  std::ifstream in(std::string(SLOSH_SOURCE_DIR) + "/docs/speed_violent.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string n; std::getline(header, n, ',');) names.push_back(n);
  while (std::getline(in, line)) {
    // the third column is quoted and holds no comma-quote pair
    std::vector<std::string> cells;
    for (std::size_t i = 0; i < line.size();) {
      if (line[i] == '"') {
        const std::size_t end = line.find('"', i + 1);
        cells.push_back(line.substr(i + 1, end - i - 1));
        i = end + 2;
      } else {
        const std::size_t end = line.find(',', i);
        cells.push_back(line.substr(i, end == std::string::npos ? std::string::npos : end - i));
        i = end == std::string::npos ? line.size() : end + 1;
      }
    }
    if (cells.size() == names.size() && cells[1] == label) {
      std::map<std::string, std::string> row;
      for (std::size_t k = 0; k < names.size(); ++k) row[names[k]] = cells[k];
      return row;
    }
  }
  return {};
}

// The fast preset's 8-member ensemble (seed 1, two at a time) in the paper's tank under
// A sin(2 pi t) m/s^2 for 10 s, gauges at 0.01 m and 0.39 m, the base shear over 0.01 s (the
// cases of bench/support/violent_cases.hpp).
core::RunResult fast_ensemble(double amplitude) {
  json accel = json::array();
  for (int k = 0; k * 0.005 <= 10.0 + 1e-12; ++k)
    accel.push_back(amplitude * std::sin(2.0 * M_PI * k * 0.005));
  const json doc = {
      {"tank", {{"length", 0.4}, {"breadth", 0.3}, {"height", 0.4}, {"fill_height", 0.1}}},
      {"excitation", {{"record", {{"dt", 0.005}, {"accel", accel}, {"units", "m/s2"}}}}},
      {"numerics", {{"preset", "fast"}}},
      {"ensemble", {{"members", 8}, {"seed", 1}}},
      {"output", {{"interval", 0.01}, {"force_window", 0.01},
                  {"probes", json::array({{{"name", "left"}, {"x", 0.01}}, {{"name", "right"}, {"x", 0.39}}})}}}};
  core::RunControl control;
  control.threads = 2;
  return run_job(parse_job(doc), control);
}

// The ensemble is a sample of a chaotic flow: another build (another summation order) gives
// another sample of the same distribution, so each mean may move by the standard error of the
// difference of two 8-member means, sqrt(2) sd / sqrt(8); 3 of them (a 0.3 % chance for a
// normal spread) is the tolerance. The sd is the file's, this run's own spread being the same
// within sampling.
TEST(ViolentError, TheFastPresetsEnsembleIsTheChartsRow) {
  const auto row = violent_row("fast");
  ASSERT_FALSE(row.empty()) << "docs/speed_violent.csv has no row fast";
  const core::RunResult r = fast_ensemble(0.5);
  ASSERT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  ASSERT_TRUE(r.ensemble);
  const core::EnsembleResult& e = *r.ensemble;
  const double k = 3.0 * std::sqrt(2.0 / 8.0);
  const std::vector<std::tuple<const char*, const char*, double>> checks = {
      {"left_mean_m", "left_sd_m", e.probe_max[0].mean},
      {"right_mean_m", "right_sd_m", e.probe_max[1].mean},
      {"force_mean_n_per_m", "force_sd_n_per_m", e.force_max_abs.mean}};
  for (const auto& [mean, sd, got] : checks) {
    const double stated = std::stod(row.at(mean)), spread = std::stod(row.at(sd));
    EXPECT_NEAR(got, stated, k * spread) << mean << " (sd " << spread << ")";
  }
  std::printf("[ measured ] fast on case (i): left and right peaks %.4f and %.4f m, max |base "
              "shear| %.2f N/m (8-member means)\n",
              e.probe_max[0].mean, e.probe_max[1].mean, e.force_max_abs.mean);
}

// Case (ii) of docs/convergence.md, roof impacts (1.5 sin(2 pi t) m/s^2, 10 s): the fast
// preset's 8-member ensemble is the one of docs/preset_sine15_fast.json (7 of 8 members ran
// through, 42 % above the stiff reference's base shear) within the same three standard errors
// of a difference of two means as above, and the stiff reference scheme's figure it is compared
// with is docs/convergence_sine15_b5000.json's (read here, as the document states it).
TEST(ViolentError, TheFastPresetsRoofImpactEnsembleIsTheDocumentsRow) {
  const json stated = json::parse(std::ifstream(std::string(SLOSH_SOURCE_DIR) +
                                                "/docs/preset_sine15_fast.json"));
  const json reference = json::parse(std::ifstream(std::string(SLOSH_SOURCE_DIR) +
                                                   "/docs/convergence_sine15_b5000.json"));
  const core::RunResult r = fast_ensemble(1.5);
  ASSERT_TRUE(r.ensemble);
  const core::EnsembleResult& e = *r.ensemble;
  ASSERT_GE(e.succeeded, 2) << "fewer than two members ran through";
  const json& f = stated.at("ensembles").at("8").at("force");
  const double mean = f.at("mean").get<double>(), sd = f.at("sd").get<double>();
  const double n = stated.at("succeeded").get<double>(), m = e.succeeded;
  EXPECT_NEAR(e.force_max_abs.mean, mean, 3.0 * sd * std::sqrt(1.0 / n + 1.0 / m))
      << "sd " << sd << ", " << e.succeeded << " members ran through";
  // above the stiff reference's finest level: the difference of the two means exceeds two
  // standard errors of that difference (a 2.3 % chance for normal spreads if it did not)
  const json& finest = reference.at("cases").at("sine15").at("levels").back().at("force");
  const double ref = finest.at("mean").get<double>(), ref_se = finest.at("standard_error").get<double>();
  std::printf("[ measured ] fast on roof impacts: max |base shear| %.1f N/m (%d of 8 members), "
              "stiff reference %.1f +- %.1f N/m\n", e.force_max_abs.mean, e.succeeded, ref, ref_se);
  EXPECT_GT(e.force_max_abs.mean - ref, 2.0 * std::hypot(e.force_max_abs.sd / std::sqrt(m), ref_se));
}

}  // namespace
}  // namespace slosh::api
