// slosh: the command-line runner. `slosh run JOB.json` executes one job document end to end.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "slosh/api/default_job.hpp"
#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"
#include "campaign.hpp"
#include "slosh/io/record_reader.hpp"
#include "slosh/io/result_writer.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInvalid = 1;   // invalid job document or record
constexpr int kExitUsage = 2;     // bad command line
constexpr int kExitDiverged = 3;  // the run diverged or stopped out of range (files hold the series)
constexpr int kExitIo = 4;        // results could not be written

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: slosh run JOB.json|--default [-o RESULT.h5] [--json RESULT.json]\n"
               "                 [--csv RESULT.csv] [--max-particles N] [--max-duration S]\n"
               "                 [--max-steps N] [--max-record-points N] [--threads N]\n"
               "                 [--ensemble N] [--progress FILE] [--quiet]\n"
               "       slosh default-job            print the embedded default job document\n"
               "       slosh validate JOB.json      check a job document, print its parameters\n"
               "       slosh campaign plan|slurm|run|collect ...   a grid of jobs (slosh campaign\n"
               "                                    --help)\n"
               "\n"
               "Runs a sloshing job document (see docs/job.md). Progress goes\n"
               "to stderr; --progress FILE also keeps FILE (JSON: fraction, sim_time,\n"
               "steps_per_second, eta_seconds, written atomically) up to date, which is how\n"
               "sloshd --executor slurm follows a run on a cluster node. --ensemble N runs N\n"
               "members (the job's \"ensemble\" with N members), --threads of them at once.\n"
               "Exit status:\n"
               "0 succeeded, 1 invalid input, 2 usage, 3 diverged or out of range (the model's\n"
               "limits; the files hold what was computed until then), 4 results could not be\n"
               "written.\n");
}

struct Options {
  std::string command, job_path, h5, json, csv, progress;
  bool use_default = false, quiet = false;
  int threads = 1;
  int ensemble = 0;  // --ensemble N: members, 0 = as the job says
  slosh::api::Limits limits;
};

bool parse_number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end && *end == '\0' && std::isfinite(out);
}

bool parse_args(int argc, char** argv, Options& o) {
  if (argc < 2) return false;
  o.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "slosh: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    double num = 0.0;
    if (a == "-o" || a == "--h5") {
      const char* v = value("-o"); if (!v) return false; o.h5 = v;
    } else if (a == "--json") {
      const char* v = value("--json"); if (!v) return false; o.json = v;
    } else if (a == "--csv") {
      const char* v = value("--csv"); if (!v) return false; o.csv = v;
    } else if (a == "--progress") {
      const char* v = value("--progress"); if (!v) return false; o.progress = v;
    } else if (a == "--max-particles" || a == "--max-duration" || a == "--max-steps" ||
               a == "--max-record-points") {
      const char* v = value(a.c_str());
      if (!v) return false;
      if (!parse_number(v, num) || num <= 0) {
        std::fprintf(stderr, "slosh: %s must be a positive number, got '%s'\n", a.c_str(), v);
        return false;
      }
      if (a == "--max-particles") o.limits.max_particles = static_cast<std::int64_t>(num);
      else if (a == "--max-duration") o.limits.max_duration = num;
      else if (a == "--max-record-points") o.limits.max_record_points = std::size_t(num);
      else o.limits.max_steps = static_cast<std::int64_t>(num);
    } else if (a == "--threads") {
      const char* v = value("--threads");
      if (!v) return false;
      if (!parse_number(v, num) || num < 1 || num > 64) {
        std::fprintf(stderr, "slosh: --threads must be a number from 1 to 64, got '%s'\n", v);
        return false;
      }
      o.threads = static_cast<int>(num);
    } else if (a == "--ensemble") {
      const char* v = value("--ensemble");
      if (!v) return false;
      if (!parse_number(v, num) || num != std::floor(num) || num < 2 || num > 64) {
        std::fprintf(stderr, "slosh: --ensemble must be a whole number from 2 to 64, got '%s'\n", v);
        return false;
      }
      o.ensemble = static_cast<int>(num);
    } else if (a == "--default") {
      o.use_default = true;
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (a == "-h" || a == "--help") {
      usage(stdout);
      std::exit(kExitOk);
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "slosh: unknown option %s\n", a.c_str());
      return false;
    } else if (o.job_path.empty()) {
      o.job_path = a;
    } else {
      std::fprintf(stderr, "slosh: unexpected argument %s\n", a.c_str());
      return false;
    }
  }
  return true;
}

// the --progress file: the latest report as one JSON object, replaced atomically
void write_progress(const std::string& path, const slosh::core::Progress& p) {
  try {
    slosh::io::write_file_atomic(path, nlohmann::json{{"fraction", p.fraction},
                                                      {"sim_time", p.sim_time},
                                                      {"steps_per_second", p.steps_per_second},
                                                      {"eta_seconds", p.eta_seconds},
                                                      {"steps", p.steps}}
                                               .dump() +
                                           "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: warning: %s\n", e.what());  // progress is advisory
  }
}

std::string format_seconds(double s) {
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%.0f min", s / 60.0);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "campaign") == 0)
    return slosh::cli::campaign_main(argc - 2, argv + 2);
  if (argc >= 2 && (std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0)) {
    usage(stdout);
    return kExitOk;
  }
  Options o;
  if (!parse_args(argc, argv, o)) {
    usage(stderr);
    return kExitUsage;
  }
  if (o.command == "default-job") {
    std::cout << slosh::api::default_job().dump(2) << "\n";
    return kExitOk;
  }
  if (o.command != "run" && o.command != "validate") {
    std::fprintf(stderr, "slosh: unknown command '%s'\n", o.command.c_str());
    usage(stderr);
    return kExitUsage;
  }
  if (o.job_path.empty() == !o.use_default) {
    std::fprintf(stderr, "slosh: give one job document, or --default\n");
    return kExitUsage;
  }

  // read and validate the job document
  nlohmann::json doc;
  slosh::api::ParseContext ctx;
  ctx.limits = o.limits;
  if (o.use_default) {
    doc = slosh::api::default_job();
  } else {
    try {
      doc = nlohmann::json::parse(slosh::io::read_text_file(o.job_path));
    } catch (const nlohmann::json::parse_error& e) {
      std::fprintf(stderr, "slosh: %s is not valid JSON: %s\n", o.job_path.c_str(), e.what());
      return kExitInvalid;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "slosh: %s\n", e.what());
      return kExitInvalid;
    }
    ctx.base_dir = std::filesystem::path(o.job_path).parent_path().string();
  }
  // validated with the document, as if the job had said it (a document that is not an object
  // is left for parse_job to refuse)
  if (o.ensemble > 0 && doc.is_object()) {
    if (!doc.contains("ensemble") || !doc["ensemble"].is_object())
      doc["ensemble"] = nlohmann::json::object();
    doc["ensemble"]["members"] = o.ensemble;
  }
  slosh::api::JobSpec job;
  try {
    job = slosh::api::parse_job(doc, ctx);
  } catch (const slosh::api::ValidationError& e) {
    std::fprintf(stderr, "slosh: invalid job: %s\n", e.what());
    return kExitInvalid;
  }
  const nlohmann::json effective = slosh::api::effective_parameters(job);
  if (o.command == "validate") {
    std::cout << effective.dump(2) << "\n";
    return kExitOk;
  }

  // run with progress on stderr
  const bool tty = isatty(STDERR_FILENO);
  slosh::core::RunControl control;
  control.progress_interval = tty ? 0.5 : (o.progress.empty() ? 5.0 : 1.0);
  control.threads = o.threads;
  if (!o.quiet || !o.progress.empty()) {
    control.on_progress = [tty, &o](const slosh::core::Progress& p) {
      if (!o.progress.empty()) write_progress(o.progress, p);
      if (o.quiet) return;
      std::fprintf(stderr, "%s%5.1f%%  t = %7.3f s  %8.0f steps/s  ETA %s%s", tty ? "\r" : "",
                   100.0 * p.fraction, p.sim_time, p.steps_per_second,
                   format_seconds(p.eta_seconds).c_str(), tty ? "   " : "\n");
    };
  }
  if (!o.quiet) {
    const std::string what =
        job.model == slosh::api::Model::kPotential
            ? std::to_string(job.potential.cells_x) + " x " + std::to_string(job.potential.cells_y) + " cells"
        : effective.value("particles", 0) > 0
            ? std::to_string(effective["particles"].get<int>()) + " particles"
            : "modal";
    std::fprintf(stderr, "slosh: %s model, %s, %s s to %s s\n", slosh::api::to_string(job.model),
                 what.c_str(), std::to_string(job.start).c_str(), std::to_string(job.end).c_str());
  }
  const slosh::core::RunResult result = slosh::api::run_job(job, control);
  if (!o.quiet && tty) std::fprintf(stderr, "\n");

  // write what was asked, all or nothing
  try {
    slosh::io::write_results({o.h5, o.csv, o.json}, result, effective, job.record);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
    return kExitIo;
  }

  const auto& d = result.diagnostics;
  if (result.ensemble)
    std::fprintf(stderr, "slosh: %s, ensemble of %d members (seed %llu, %d succeeded) in %.2f s "
                 "wall; member 0:\n", slosh::core::to_string(result.status),
                 result.ensemble->members, static_cast<unsigned long long>(result.ensemble->seed),
                 result.ensemble->succeeded, d.wall_seconds);
  else {
    // what the model that ran can say of its own premises: SPH's compression (the weakly
    // compressible premise), potential flow's surface speed, nothing for the linear model
    char tail[96] = "";
    if (result.model == "sph")
      std::snprintf(tail, sizeof tail, ", max density deviation %.4f", d.max_density_deviation);
    else if (result.model == "potential")
      std::snprintf(tail, sizeof tail, ", max surface speed %.3f m/s", d.max_speed);
    std::fprintf(stderr, "slosh: %s (%s model) after %lld steps in %.2f s wall (%.1f us/step)%s\n",
                 slosh::core::to_string(result.status), result.model.c_str(),
                 static_cast<long long>(d.steps), d.wall_seconds,
                 d.steps ? 1e6 * d.wall_seconds / double(d.steps) : 0.0, tail);
  }
  if (job.model == slosh::api::Model::kAuto && !result.model_choice.empty())
    std::fprintf(stderr, "  model choice: %s\n", result.model_choice.c_str());
  for (const auto& series : result.probes)
    std::fprintf(stderr, "  probe %-8s x = %.4f m: max %+.4f m at %.3f s, min %+.4f m at %.3f s\n",
                 series.probe.name.c_str(), series.probe.x, series.peak.max, series.peak.t_max,
                 series.peak.min, series.peak.t_min);
  std::fprintf(stderr, "  max |force| %.2f N/m at %.3f s\n", result.force_max_abs, result.force_t_max);
  if (result.ensemble) {
    const slosh::core::EnsembleResult& e = *result.ensemble;
    auto line = [](const char* what, const slosh::core::EnsembleStats& st, const char* unit) {
      std::fprintf(stderr, "  %-22s mean %+.4g sd %.3g min %+.4g max %+.4g p84 %+.4g %s\n", what,
                   st.mean, st.sd, st.min, st.max, st.p84, unit);
    };
    std::fprintf(stderr, "  over the %d members that succeeded:\n", e.succeeded);
    for (std::size_t j = 0; j < result.probes.size(); ++j) {
      line(("probe " + result.probes[j].probe.name + " max").c_str(), e.probe_max[j], "m");
      line(("probe " + result.probes[j].probe.name + " min").c_str(), e.probe_min[j], "m");
    }
    line("max |force|", e.force_max_abs, "N/m");
    line("max |moment EBP|", e.moment_ebp_max_abs, "N m/m");
    line("max |moment IBP|", e.moment_ibp_max_abs, "N m/m");
  }
  if (result.status != slosh::core::RunStatus::kSucceeded) {
    std::fprintf(stderr, "slosh: %s: %s\n", slosh::core::to_string(result.status), result.reason.c_str());
    return kExitDiverged;
  }
  return kExitOk;
}
