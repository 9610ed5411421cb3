// `dem run` and `dem check`: build the state from a config, validate everything before anything
// is written, then run the stages with their stop conditions and write the outputs
// (series.csv, summary.json, XDMF+HDF5 snapshots, progress on rank 0).
#pragma once
#include <mpi.h>

#include <string>
#include <vector>

namespace dem::cases {

struct RunOptions {
  std::string config_path;
  std::string out_dir;
  std::vector<std::string> overrides;  // --set key=value
  bool quiet = false;
};

// Both are collective and throw core::InputError for bad input (exit code 2 in main).
void run_case(const RunOptions& options, MPI_Comm comm);
void check_case(const RunOptions& options, MPI_Comm comm);

}  // namespace dem::cases
