// When a run writes checkpoints and when it stops to be continued (DESIGN.md "Checkpoints and
// cluster jobs"): every `checkpoint_interval` steps, every `checkpoint_seconds` of wall time, at
// the end of each stage (run_case), on SIGTERM or SIGUSR1, before the --walltime budget runs
// out, and at --stop-at-step. A signal handler only sets a flag; the flag, rank 0's clock and the
// step decide together in one max-reduction per step, so every rank writes and stops at the same
// step. A checkpoint changes nothing in the state: the run continues the same bits whether or not
// it wrote one (core::rebuild_for_restart).
#pragma once
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

#include "cases/stage_loop.hpp"
#include "io/checkpoint.hpp"

namespace dem::cases {

// Installs the SIGTERM and SIGUSR1 handlers (once per process).
void install_checkpoint_signals();

struct CheckpointOptions {
  double walltime = 0.0;          // seconds from the start of dem; 0: no budget
  std::int64_t stop_at_step = -1;  // checkpoint and stop after this global step; < 0: never
};

class CheckpointControl {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Action { kNone = 0, kWrite = 1, kWriteAndStop = 2 };

  CheckpointControl(const io::OutputConfig& output, CheckpointOptions options,
                    std::filesystem::path dir, Clock::time_point start);

  // Collective, once per step: what the run does after this step.
  Action after_step(const core::State& state, core::Collectives& collectives);
  // Collective: writes a checkpoint of the run (rank 0 flushes the series first so the rows up
  // to this step are on disk beside it). stage: the stage running (its progress in `current`) or,
  // with current = null, the next one to begin.
  io::CheckpointWritten write(RunContext& run, std::size_t stage, const StageResult* current);

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& stop_reason() const { return stop_reason_; }  // why the last kWriteAndStop
  const io::CheckpointWritten& last_written() const { return last_written_; }

 private:
  io::OutputConfig output_;
  CheckpointOptions options_;
  std::filesystem::path dir_;
  Clock::time_point start_, last_write_, last_step_;
  double write_seconds_ = 0.0;  // of the last checkpoint (0: none yet)
  double step_seconds_ = 0.0;   // recent wall time per step (rank 0)
  std::string stop_reason_;
  io::CheckpointWritten last_written_;
};

// The case's progress for a checkpoint (see CheckpointControl::write).
io::CaseProgress make_progress(const RunContext& run, std::size_t stage,
                               const StageResult* current, double wall_seconds);

}  // namespace dem::cases
