// Runs one stage of a case: applies the stage's settings (materials, damping, gravity, wall
// velocities), advances until a stop condition holds, and writes the series rows, snapshots and
// progress lines on the way. Stop decisions use only exactly reduced quantities, so they happen
// at the same step on any rank count.
#pragma once
#include <string>

#include "cases/selections.hpp"
#include "core/advance.hpp"
#include "core/measures.hpp"
#include "io/case_config.hpp"
#include "io/run_outputs.hpp"
#include "io/snapshot_writer.hpp"

namespace dem::cases {

struct StageResult {
  std::string name;
  std::int64_t steps = 0;
  double time = 0.0;
  double wall_seconds = 0.0;
  std::string end_reason;  // "stop_ratio", "max_steps", "max_time"
  core::Measures final;
};

struct RunContext {
  const io::CaseConfig& config;
  core::State& state;
  core::Halo& halo;
  core::Collectives& collectives;
  core::StageTimers& timers;
  io::SeriesWriter& series;
  io::SnapshotWriter* snapshots;  // null: none
  bool verbose;                   // rank 0 and not quiet
  const std::vector<Selection>& selections;
  // Per series row: time, then per selection force (3) and mean centre (3); for the reports.
  std::vector<std::vector<double>> selection_rows;
};

StageResult run_stage(RunContext& run, const io::StageConfig& stage);
std::vector<std::string> series_columns(const core::State& state,
                                        const std::vector<Selection>& selections);

}  // namespace dem::cases
