// The `dem` executable (DESIGN.md "Command line"):
//   dem run CASE.toml [--out DIR] [--set key=value ...] [--restart FILE|latest] [--walltime S]
//   dem check CASE.toml        dem info CHECKPOINT.h5
// Exit codes: 0 success (also a run stopped at a checkpoint to be continued), 2 bad input
// (config, mesh, data file, checkpoint, command line), 1 runtime fault.
#include <malloc.h>
#include <mpi.h>

#include <cstdio>
#include <cstdlib>

#include <CLI/CLI.hpp>

#include "cases/run_case.hpp"
#include "core/errors.hpp"

namespace {

int run_main(int argc, char** argv, int rank) {
  CLI::App app{"dem: MPI-parallel DEM for geogrid-reinforced granular soil"};
  app.require_subcommand(1);
  dem::cases::RunOptions options;
  CLI::App* run = app.add_subcommand("run", "run a case");
  run->add_option("case", options.config_path, "case file (TOML)")->required();
  run->add_option("--out", options.out_dir, "output folder (default out/<case name>)");
  run->add_option("--set", options.overrides, "override a config value: key=value (repeatable)");
  run->add_flag("--quiet", options.quiet, "no progress lines");
  run->add_option("--restart", options.restart,
                  "continue from a checkpoint file, or 'latest' (the newest in OUT/checkpoints)");
  run->add_flag("--allow-config-change", options.allow_config_change,
                "restart even if the config (outside [output]) changed since the checkpoint");
  run->add_option("--walltime", options.walltime,
                  "wall-time budget in seconds: checkpoint and exit 0 before it runs out")
      ->check(CLI::PositiveNumber);
  run->add_option("--stop-at-step", options.stop_at_step,
                  "checkpoint and exit 0 after this global step")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--step-trace", options.step_trace,
                "write each step's stage seconds to OUT/step_trace_rank<R>.csv (diagnostic)");
  CLI::App* check = app.add_subcommand("check", "validate a case and print its parameters");
  check->add_option("case", options.config_path, "case file (TOML)")->required();
  check->add_option("--set", options.overrides, "override a config value: key=value (repeatable)");
  std::string checkpoint_file;
  CLI::App* info = app.add_subcommand("info", "show what a checkpoint file holds");
  info->add_option("checkpoint", checkpoint_file, "checkpoint file (HDF5)")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (rank == 0) app.exit(e);
    return e.get_exit_code() == 0 ? 0 : 2;
  }
  try {
    if (run->parsed()) dem::cases::run_case(options, MPI_COMM_WORLD);
    else if (info->parsed()) dem::cases::print_checkpoint_info(checkpoint_file, MPI_COMM_WORLD);
    else dem::cases::check_case(options, MPI_COMM_WORLD);
  } catch (const dem::core::InputError& e) {
    if (rank == 0) std::fprintf(stderr, "dem: input error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem: error on rank %d: %s\n", rank, e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Freed memory stays with the process for the next use: the big temporary arrays of rebuilds
  // and checkpoints then do not page-fault afresh every time (the first touch of a page costs
  // more than writing it, on virtual machines several times more).
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Open MPI's default MPI-IO (OMPIO) opens every file with a named POSIX semaphore (sharedfp
  // "sm") that a rank killed inside the open leaves locked: the next run writing a file of that
  // name (a checkpoint after a crash) would hang. ROMIO has no such state. A user's own choice
  // (OMPI_MCA_io set) is kept; other MPI libraries ignore the variable.
  setenv("OMPI_MCA_io", "romio321", 0);
  // A process started without a launcher (a singleton: `dem check`, a 1-rank run) starts its
  // own PMIx server. Its munge security component, where munge is installed (Slurm) but munged
  // is not running, retries for 2.3 s before giving up; "native" (user ids over a local socket)
  // serves a server and client of one user at once. Under mpirun or srun the launcher's server
  // chose the security mode, so nothing is changed there.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                        std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_RANK") != nullptr;
  if (!launched) setenv("PMIX_MCA_psec", "native", 0);
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const int code = run_main(argc, argv, rank);
  if (code == 1) MPI_Abort(MPI_COMM_WORLD, 1);  // a fault on one rank must not leave others waiting
  MPI_Finalize();
  return code;
}
