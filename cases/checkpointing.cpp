#include "cases/checkpointing.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <limits>

namespace dem::cases {

namespace {

volatile std::sig_atomic_t g_signal = 0;  // the last checkpoint signal received (0: none)

extern "C" void on_checkpoint_signal(int signal) { g_signal = signal; }

double seconds_between(CheckpointControl::Clock::time_point a,
                       CheckpointControl::Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Rank 0's value on every rank (values written as attributes must agree).
double rank_zero_value(core::Collectives& col, double value) {
  return col.max(col.rank() == 0 ? value : -std::numeric_limits<double>::infinity());
}

const char* signal_name(int signal) {
  return signal == SIGTERM ? "SIGTERM" : signal == SIGUSR1 ? "SIGUSR1" : "a signal";
}

}  // namespace

void install_checkpoint_signals() {
  struct sigaction action {};
  action.sa_handler = on_checkpoint_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGUSR1, &action, nullptr);
}

CheckpointControl::CheckpointControl(const io::OutputConfig& output, CheckpointOptions options,
                                     std::filesystem::path dir, Clock::time_point start)
    : output_(output),
      options_(options),
      dir_(std::move(dir)),
      start_(start),
      last_write_(Clock::now()),
      last_step_(Clock::now()) {}

CheckpointControl::Action CheckpointControl::after_step(const core::State& s,
                                                        core::Collectives& col) {
  int local = 0;  // codes of Action, with 3 = the wall-time budget and 4 = a signal
  if (g_signal != 0) local = 4;
  if (col.rank() == 0) {
    const auto now = Clock::now();
    step_seconds_ = 0.9 * step_seconds_ + 0.1 * seconds_between(last_step_, now);
    last_step_ = now;
    if (options_.walltime > 0.0) {
      // Room for the checkpoint (twice the last one's time, or a guess at 100 MB/s) and a few
      // steps; decided on rank 0's clock only.
      const double write = write_seconds_ > 0.0 ? write_seconds_
                                                : 1.0 + 400.0 * s.bodies.size() / 100e6;
      const double reserve = std::max(2.0 * write, 1.0) + 5.0 * step_seconds_;
      if (seconds_between(start_, now) + reserve >= options_.walltime) local = std::max(local, 3);
    }
    if (output_.checkpoint_seconds > 0.0 &&
        seconds_between(last_write_, now) >= output_.checkpoint_seconds)
      local = std::max(local, 1);
  }
  if (output_.checkpoint_interval > 0 && s.step % output_.checkpoint_interval == 0)
    local = std::max(local, 1);
  if (options_.stop_at_step >= 0 && s.step == options_.stop_at_step) local = std::max(local, 2);
  const int code = static_cast<int>(col.max(static_cast<double>(local)));
  switch (code) {
    case 0: return Action::kNone;
    case 1: return Action::kWrite;
    case 2: stop_reason_ = "--stop-at-step"; break;
    case 3: stop_reason_ = "the --walltime budget"; break;
    default:  // the rank that saw it may not be rank 0: name it generically there
      stop_reason_ = g_signal != 0 ? signal_name(g_signal) : "a signal (on another rank)";
  }
  return Action::kWriteAndStop;
}

io::CaseProgress make_progress(const RunContext& run, std::size_t stage,
                               const StageResult* current, double wall_seconds) {
  const io::CaseConfig& c = run.config;
  io::CaseProgress p;
  p.case_name = c.name;
  p.config_hash = c.config_hash;
  p.stage = static_cast<std::int64_t>(stage);
  p.stage_name = stage < c.stages.size() ? c.stages[stage].name : "";
  if (current) {
    p.stage_steps = current->steps;
    p.stage_time = current->time;
    p.stage_wall_seconds = current->wall_seconds;
    if (current->rest_window >= 0)
      p.stage_rest_mark = {static_cast<double>(current->rest_window), current->rest_mark.x(),
                           current->rest_mark.y(), current->rest_mark.z()};
  }
  for (const StageResult& r : run.completed)
    p.completed.push_back({r.name, r.end_reason, r.steps, r.time, r.wall_seconds, r.final});
  for (const Selection& sel : run.selections) {
    p.selection_names.push_back(sel.name);
    p.selection_gids.emplace_back(sel.gids.begin(), sel.gids.end());
  }
  p.report_rows = run.report_rows;
  p.report_events = nlohmann::json(run.fabric_events).dump();
  p.report_reference = run.report_reference;
  for (const auto& [k, x] : run.travel_from) p.travel_from.insert(p.travel_from.end(), {static_cast<double>(k), x.x(), x.y(), x.z()});
  if (run.snapshots) p.snapshots = run.snapshots->entries();
  p.wall_seconds = wall_seconds;
  p.jobs = run.jobs;
  return p;
}

io::CheckpointWritten CheckpointControl::write(RunContext& run, std::size_t stage,
                                               const StageResult* current) {
  run.series.flush();
  // Attributes are written collectively: every rank passes rank 0's clock.
  const double wall = rank_zero_value(
      run.collectives, run.wall_seconds_before + seconds_between(start_, Clock::now()));
  StageResult progress_of_stage;
  if (current) {
    progress_of_stage = *current;
    progress_of_stage.wall_seconds = rank_zero_value(run.collectives, current->wall_seconds);
  }
  const io::CheckpointWritten w = io::write_checkpoint(
      run.comm, run.state, make_progress(run, stage, current ? &progress_of_stage : nullptr, wall),
      dir_, static_cast<int>(output_.checkpoint_keep));
  write_seconds_ = w.seconds;
  last_written_ = w;
  last_write_ = Clock::now();
  if (run.verbose)
    std::printf("checkpoint %s: step %lld, %.1f MB in %.2f s\n", w.path.string().c_str(),
                static_cast<long long>(run.state.step), w.bytes / 1e6, w.seconds);
  return w;
}

}  // namespace dem::cases
