// The command-line runner as a user drives it: `slosh run`, `validate`, `default-job`, the
// exit statuses 0-4, and a campaign planned, run here and collected. Needs neither Slurm nor
// root: every run is local and small.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "slosh/io/process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSlosh = SLOSH_CLI_PATH;

// A fresh folder for one test, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "slosh_cli_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const json& doc) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << doc.dump(2);
    return path;
  }
  static slosh::io::CommandResult slosh(std::vector<std::string> args) {
    args.insert(args.begin(), kSlosh);
    return slosh::io::run_command(args);
  }
  static json read(const std::string& path) {
    std::ifstream in(path);
    return json::parse(in);
  }
  fs::path dir_;
};

// The paper tank, a 0.3 s synthetic record, SPH at 20 particles across: a run of a second.
json small_job() {
  return {{"tank", {{"length", 0.4}, {"breadth", 0.3}, {"height", 0.4}, {"fill_height", 0.1}}},
          {"excitation", {{"record", {{"synthetic", {{"duration", 0.3}, {"pga_g", 0.2}, {"seed", 1}}}}}}},
          {"numerics", {{"preset", "paper"}, {"particles_x", 20}, {"dt", 1e-4}}},
          {"output", {{"interval", 0.01}, {"probes", json::array({{{"name", "left"}, {"x", 0.01}}})}}}};
}

TEST_F(CliTest, RunWritesTheResultsAndExitsZero) {
  const std::string job = write("job.json", small_job());
  const std::string out = (dir_ / "result.json").string(), csv = (dir_ / "result.csv").string();
  const auto r = slosh({"run", job, "--json", out, "--csv", csv, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json result = read(out);
  EXPECT_EQ(result.at("status"), "succeeded");
  // a sample every 0.01 s from 0 to the record's last time
  const double end = result.at("end_time").get<double>();
  EXPECT_GT(end, 0.28);
  EXPECT_EQ(result.at("time").size(), static_cast<std::size_t>(end / 0.01 + 1e-6) + 1);
  EXPECT_GT(result.at("diagnostics").at("steps").get<int>(), 1000);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,left,force,kinetic_energy,moment_ebp,moment_ibp,roof_force");
}

// The summary line names the model that ran and what it can say of its own premises: SPH its
// density deviation, potential flow its surface speed (not a density deviation it does not
// have); "model": "auto" adds the choice and its reasons.
TEST_F(CliTest, SummaryLineSpeaksOfTheModelThatRan) {
  json job = small_job();
  job["model"] = "potential";
  job.erase("numerics");
  job["potential"] = {{"cells_x", 20}, {"cells_y", 5}};
  auto r = slosh({"run", write("potential.json", job)});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("succeeded (potential model)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("max surface speed"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("density deviation"), std::string::npos) << r.err;
  r = slosh({"run", write("sph.json", small_job())});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("succeeded (sph model)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("max density deviation"), std::string::npos) << r.err;
  job["model"] = "auto";
  r = slosh({"run", write("auto.json", job)});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("  model choice: "), std::string::npos) << r.err;
}

TEST_F(CliTest, InvalidJobExitsOneNamingTheField) {
  json doc = small_job();
  doc["tank"]["fill_height"] = 0.5;  // above the roof
  const auto r = slosh({"run", write("job.json", doc), "--quiet"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("tank.fill_height"), std::string::npos) << r.err;
  const auto v = slosh({"validate", write("job.json", doc)});
  EXPECT_EQ(v.status, 1);
  EXPECT_NE(v.err.find("tank.fill_height"), std::string::npos) << v.err;
}

TEST_F(CliTest, UsageErrorsExitTwo) {
  EXPECT_EQ(slosh({}).status, 2);
  EXPECT_EQ(slosh({"run"}).status, 2);
  EXPECT_EQ(slosh({"run", write("job.json", small_job()), "--no-such-flag"}).status, 2);
  EXPECT_EQ(slosh({"frobnicate"}).status, 2);
}

// A density limit below what the first steps reach ends the run as diverged: exit 3, with the
// result written and the reason in it.
TEST_F(CliTest, DivergedRunExitsThreeWithTheReason) {
  json doc = small_job();
  doc["numerics"]["max_density_deviation"] = 1e-4;
  const std::string out = (dir_ / "result.json").string();
  const auto r = slosh({"run", write("job.json", doc), "--json", out, "--quiet"});
  EXPECT_EQ(r.status, 3) << r.err;
  const json result = read(out);
  EXPECT_EQ(result.at("status"), "diverged");
  EXPECT_NE(result.at("reason").get<std::string>().find("density deviation"), std::string::npos);
}

TEST_F(CliTest, UnwritableResultExitsFour) {
  const std::string out = (dir_ / "no" / "such" / "folder" / "result.json").string();
  const auto r = slosh({"run", write("job.json", small_job()), "--json", out, "--quiet"});
  EXPECT_EQ(r.status, 4) << r.err;
  EXPECT_NE(r.err.find("result.json"), std::string::npos) << r.err;
}

TEST_F(CliTest, ValidateAndDefaultJobAgree) {
  const auto d = slosh({"default-job"});
  ASSERT_EQ(d.status, 0);
  const json doc = json::parse(d.out);
  const auto v = slosh({"validate", write("default.json", doc)});
  ASSERT_EQ(v.status, 0) << v.err;
  const json effective = json::parse(v.out);
  EXPECT_EQ(effective.at("tank").at("length"), doc.at("tank").at("length"));
  EXPECT_GT(effective.at("particles").get<int>(), 0);
}

// A grid of two tanks under one synthetic record with the linear model: planned, run here two
// at a time, and collected into a table with a row per task; collecting a plan that has not run
// reports the missing tasks with exit 3.
TEST_F(CliTest, CampaignPlansRunsAndCollects) {
  const json spec = {
      {"base", {{"model", "linear"}, {"tank", {{"breadth", 1.0}}}, {"output", {{"interval", 0.02}}}}},
      {"tank_lengths", {0.4, 0.8}},
      {"fill_heights", {0.1}},
      {"freeboards", {0.2}},
      {"records", json::array({{{"synthetic", {{"duration", 2.0}, {"pga_g", 0.1}, {"seed", 2}}}}})}};
  const std::string plan = (dir_ / "plan").string();
  auto r = slosh({"campaign", "plan", write("spec.json", spec), "-o", plan});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(plan) / "jobs"));
  r = slosh({"campaign", "collect", plan});
  EXPECT_EQ(r.status, 3) << r.out << r.err;  // nothing has run yet
  r = slosh({"campaign", "run", plan, "-j", "2"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::ifstream in(fs::path(plan) / "campaign.csv");
  std::string line;
  int rows = 0;
  std::getline(in, line);  // header
  EXPECT_NE(line.find("tank_length_m"), std::string::npos) << line;
  while (std::getline(in, line)) rows += !line.empty();
  EXPECT_EQ(rows, 2);
  json bad = spec;
  bad.erase("tank_lengths");
  EXPECT_EQ(slosh({"campaign", "plan", write("bad.json", bad), "-o", (dir_ / "bad").string()}).status, 1);
}

// A campaign's base without "model" plans every task with "model": "auto" (linear, potential
// flow or SPH as each tank needs); a base that names a model keeps it.
TEST_F(CliTest, CampaignDefaultsToTheAutomaticModel) {
  json spec = {
      {"base", {{"tank", {{"breadth", 1.0}}}, {"output", {{"interval", 0.02}}}}},
      {"tank_lengths", {0.4}},
      {"fill_heights", {0.1}},
      {"freeboards", {0.3}},
      {"records", json::array({{{"synthetic", {{"duration", 1.0}, {"pga_g", 0.01}, {"seed", 2}}}}})}};
  const std::string plan = (dir_ / "auto").string();
  auto r = slosh({"campaign", "plan", write("spec.json", spec), "-o", plan});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read((fs::path(plan) / "jobs" / "0000.json").string()).at("model"), "auto");
  r = slosh({"campaign", "run", plan});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  // 0.01 g in the paper's tank stays within linear theory: the automatic choice is linear
  const json table = read((fs::path(plan) / "campaign.json").string());
  EXPECT_EQ(table.at("tasks").at(0).at("model"), "linear") << table.dump();
  spec["base"]["model"] = "sph";
  const std::string kept = (dir_ / "sph").string();
  ASSERT_EQ(slosh({"campaign", "plan", write("spec_sph.json", spec), "-o", kept}).status, 0);
  EXPECT_EQ(read((fs::path(kept) / "jobs" / "0000.json").string()).at("model"), "sph");
}

// --ensemble N runs the job's members (the job's "ensemble" with N members), prints their
// statistics, writes them into the result; a campaign of ensembles collects their mean and sd.
TEST_F(CliTest, EnsembleRunsPrintsAndCollectsItsStatistics) {
  const std::string out = (dir_ / "result.json").string();
  auto r = slosh({"run", write("job.json", small_job()), "--ensemble", "3", "--threads", "2",
                  "--json", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("ensemble of 3 members"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("probe left max"), std::string::npos) << r.err;
  const json result = read(out);
  EXPECT_EQ(result.at("ensemble").at("members"), 3);
  EXPECT_EQ(result.at("ensemble").at("member_peaks").size(), 3u);
  EXPECT_EQ(slosh({"run", write("job.json", small_job()), "--ensemble", "1"}).status, 2);
  EXPECT_EQ(slosh({"run", write("job.json", small_job()), "--ensemble", "x"}).status, 2);

  json base = small_job();
  base.erase("excitation");
  base["model"] = "sph";  // a campaign's default is "auto", which would not need an ensemble
  base["ensemble"] = {{"members", 2}, {"seed", 3}};
  base["tank"].erase("length");
  base["tank"].erase("height");
  base["tank"].erase("fill_height");
  const json spec = {
      {"base", base},
      {"tank_lengths", {0.4}},
      {"fill_heights", {0.1}},
      {"freeboards", {0.3}},
      {"records", json::array({{{"synthetic", {{"duration", 0.3}, {"pga_g", 0.2}, {"seed", 1}}}}})}};
  const std::string plan = (dir_ / "plan").string();
  r = slosh({"campaign", "plan", write("spec.json", spec), "-o", plan});
  ASSERT_EQ(r.status, 0) << r.err;
  r = slosh({"campaign", "run", plan});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::ifstream in(fs::path(plan) / "campaign.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  auto column = [&](const std::string& name) {
    std::vector<std::string> names, cells;
    std::stringstream h(header), c(row);
    for (std::string x; std::getline(h, x, ',');) names.push_back(x);
    for (std::string x; std::getline(c, x, ',');) cells.push_back(x);
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return k < cells.size() ? cells[k] : std::string("(no cell)");
    return std::string("(no column)");
  };
  EXPECT_EQ(column("members"), "2") << header << "\n" << row;
  EXPECT_TRUE(column("quality") == "ok" || column("quality") == "suspect") << header << "\n" << row;
  const json table = read((fs::path(plan) / "campaign.json").string());
  const json& task = table.at("tasks").at(0);
  const double mean = std::stod(column("peak_left_mean_m"));
  EXPECT_EQ(mean, task.at("ensemble_peaks").at("left").at("mean").get<double>());
  EXPECT_GE(std::stod(column("peak_left_sd_m")), 0.0);
  EXPECT_GT(std::stod(column("base_shear_max_mean_N_per_m")), 0.0);
  // the design loads' peaks (docs/loads.md), member 0's as the series
  EXPECT_EQ(std::stod(column("moment_ibp_max_abs_N_m_per_m")),
            task.at("moment_ibp_max_abs_per_m").get<double>());
  EXPECT_GT(std::stod(column("moment_ebp_max_abs_N_m_per_m")), 0.0);
  EXPECT_EQ(std::stod(column("roof_force_max_N_per_m")), 0.0);  // 0.1 m of water, 0.3 m below the roof
}

}  // namespace
