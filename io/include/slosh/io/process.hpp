#pragma once
// Child processes, started with posix_spawn (safe from any thread): Slurm's command-line tools
// (sbatch, squeue, sacct, scancel) with their output captured, for the campaign commands and the
// service's Slurm executor, and `slosh run` tasks with their output sent to a log file.

#include <sys/types.h>

#include <string>
#include <vector>

namespace slosh::io {

/// How a command ended and what it printed.
struct CommandResult {
  int status = -1;  // exit status; 128 + N after signal N; -1 when it could not be started
  std::string out;  // standard output
  std::string err;  // standard error, or why it could not be started
};

/// Runs argv (argv[0] looked up in PATH), with the environment of this process and standard
/// input from /dev/null, and waits for it.
CommandResult run_command(const std::vector<std::string>& argv);

/// Starts argv[0] (a path) with standard output and standard error appended to log_path and
/// standard input from /dev/null. Returns its pid, or -1 with errno set.
pid_t spawn_logged(const std::vector<std::string>& argv, const std::string& log_path);

/// The exit status of a waitpid() status word: the exit code, or 128 + the signal number.
int exit_status(int wait_status);

/// text quoted for a POSIX shell: in single quotes, any single quote written as '\''.
std::string shell_quote(const std::string& text);

}  // namespace slosh::io
