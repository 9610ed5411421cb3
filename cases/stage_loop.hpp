// Runs one stage of a case: applies the stage's settings (materials, damping, gravity, wall
// velocities), advances until a stop condition holds, and writes the series rows, snapshots and
// progress lines on the way. Stop decisions use only exactly reduced quantities, so they happen
// at the same step on any rank count.
#pragma once
#include <nlohmann/json.hpp>
#include <mpi.h>

#include <map>
#include <string>

#include "cases/case_builder.hpp"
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
  std::string end_reason;  // "stop_ratio", "max_steps", "max_time"; "interrupted": to continue
  core::Measures final;
  // stop_wall_rest: the window the wall was last marked in (-1: none yet) and where it was then.
  std::int64_t rest_window = -1;
  core::Vec3 rest_mark = core::Vec3::Zero();
};

class CheckpointControl;

struct RunContext {
  MPI_Comm comm;
  const io::CaseConfig& config;
  core::State& state;
  core::Halo& halo;
  core::Collectives& collectives;
  core::StageTimers& timers;
  io::SeriesWriter& series;
  io::SnapshotWriter* snapshots;  // null: none
  bool verbose;                   // rank 0 and not quiet
  const std::vector<Selection>& selections;
  // The reports' series (cases/report_rows.hpp); empty without a [report].
  std::vector<std::vector<double>> report_rows;
  // Contact fabric records taken during the run (direct_shear report), in order.
  std::vector<nlohmann::json> fabric_events;
  CheckpointControl* checkpoints = nullptr;  // null: none (dem check)
  std::vector<StageResult> completed;        // stages finished, before a restart too
  double wall_seconds_before = 0.0;          // wall time of the jobs before a restart
  std::int64_t jobs = 1;                     // this job's number in the run
  // Groups that enter at a later stage (a restart keeps those whose stage has not begun), and
  // the gid range of every [[bodies]] group.
  const std::vector<PendingGroup>* pending = nullptr;
  const std::vector<std::pair<core::Gid, core::Gid>>* group_gids = nullptr;
  // The footing report's per-body poses as its load stage began (cases/footing_report.hpp).
  std::vector<double> report_reference;
  // stop_wall_travel: per stage index, where its wall was as the stage it counts from began.
  std::map<std::int64_t, core::Vec3> travel_from;
};

// Runs stage number `index` of the config. resume: the stage's progress when a restarted run
// continues it (its set-up, e.g. clump replacement and selection actions, was done already);
// null: the stage begins. Returns with end_reason "interrupted" when a checkpoint stop came.
StageResult run_stage(RunContext& run, std::size_t index, const StageResult* resume = nullptr);
std::vector<std::string> series_columns(const core::State& state,
                                        const std::vector<Selection>& selections);

}  // namespace dem::cases
