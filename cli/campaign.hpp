#pragma once
// `slosh campaign`: a screening campaign, a grid of tanks x records x scalings expanded into job
// documents in one directory, run as one Slurm job array or locally, and collected into one
// table. The directory holds everything (docs/slurm.md):
//   plan.json                 the spec and the list of tasks
//   records/                  copies of the record files the spec names
//   jobs/NNNN.json            one job document per task
//   results/NNNN.{json,csv,h5,xmf}   what `slosh run` wrote for the task
//   results/NNNN.exit         the exit status of `slosh run` for the task
//   logs/NNNN.log             its stderr (progress and summary)
//   campaign.sbatch           the Slurm batch script (slosh campaign slurm)
//   campaign.csv, campaign.json   the collected table (slosh campaign collect)

namespace slosh::cli {

/// Runs `slosh campaign ARGS...`; args[0] is the sub-command (plan, slurm, run, collect).
/// Returns the process exit status: 0 done (collect: every task succeeded), 1 invalid spec or
/// plan, 2 usage, 3 (collect, run, slurm --wait) some tasks are missing, failed or diverged,
/// 4 files could not be written or Slurm refused the job.
int campaign_main(int argc, char** argv);

}  // namespace slosh::cli
