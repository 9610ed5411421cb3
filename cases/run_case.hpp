// `dem run` and `dem check`: build the state from a config (or restore it from a checkpoint),
// validate everything before anything is written, then run the stages with their stop
// conditions and write the outputs (series.csv, summary.json, XDMF+HDF5 snapshots, checkpoints,
// progress on rank 0).
#pragma once
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace dem::cases {

struct RunOptions {
  std::string config_path;
  std::string out_dir;
  std::vector<std::string> overrides;  // --set key=value
  bool quiet = false;
  std::string restart;                 // --restart FILE or "latest"; empty: start afresh
  bool allow_config_change = false;    // --allow-config-change
  double walltime = 0.0;               // --walltime seconds; 0: none
  std::int64_t stop_at_step = -1;      // --stop-at-step
  bool step_trace = false;             // --step-trace (cases/step_trace.hpp)
};

// Both are collective and throw core::InputError for bad input (exit code 2 in main).
// run_case returns normally (exit 0) also when it stopped at a checkpoint to be continued; it
// writes `<out>/done` when the case has finished.
void run_case(const RunOptions& options, MPI_Comm comm);
void check_case(const RunOptions& options, MPI_Comm comm);
// `dem info FILE`: prints what a checkpoint holds (rank 0); InputError when it cannot be read.
void print_checkpoint_info(const std::string& file, MPI_Comm comm);

}  // namespace dem::cases
