// One time step (DESIGN.md "One time step"), each stage timed:
//   rebuild decision (exact global max displacement) -> migrate, ghosts, lists, histories
//   or forward ghost update; pebble positions; pair, bond and wall forces (pass 1); gather (pass 2);
//   exact wall reactions; one collective fault check; integration; wall motion; clock.
// rebuild() is also called directly at setup and whenever the configuration changes
// (walls added or removed, stage change).
#pragma once
#include <array>
#include <cstdint>
#include <chrono>
#include <string_view>
#include <vector>

#include "core/interfaces.hpp"
#include "core/state.hpp"

namespace dem::core {

enum class Stage : int {
  kRebuild, kGhostUpdate, kPebbles, kPairForces, kBondForces, kWallForces, kGather, kWallReduce, kFaultCheck,
  kIntegrate, kRebuildCheck, kCount
};
std::string_view stage_name(Stage s);

// Accumulated wall-clock seconds per stage of advance(). With `trace` on, also each step's
// seconds per stage and its step number (`dem run --step-trace`: where a rank loses time).
struct StageTimers {
  using PerStage = std::array<float, static_cast<int>(Stage::kCount)>;
  std::array<double, static_cast<int>(Stage::kCount)> seconds{};
  bool trace = false;
  std::vector<std::int64_t> trace_step;
  std::vector<PerStage> trace_seconds;
  void add(Stage s, double dt) {
    seconds[static_cast<int>(s)] += dt;
    if (trace) this_step_[static_cast<int>(s)] += static_cast<float>(dt);
  }
  void end_step(std::int64_t step) {
    if (!trace) return;
    trace_step.push_back(step);
    trace_seconds.push_back(this_step_);
    this_step_ = {};
  }

 private:
  PerStage this_step_{};
};

void rebuild(State& state, Halo& halo, Collectives& collectives);

// The positions of the owned pebbles at the last neighbour rebuild, sorted by pebble key: what a
// restarted run needs so that its next rebuild happens at the same step as if it had never
// stopped (the rebuild decision compares against them).
struct RebuildReference {
  std::vector<std::int64_t> key;
  std::vector<Vec3> x;
};
// The first rebuild of a run restarted from a checkpoint: migration, ghosts, lists (with twice
// the skin, see advance.cpp) and the checkpoint's histories, but the time step, the wall marks
// and the rebuild reference stay as the checkpoint left them (restored before the call). So the
// trajectory does not depend on when, or whether, checkpoints were written.
void rebuild_for_restart(State& state, Halo& halo, Collectives& collectives,
                         const RebuildReference& reference);
void advance(State& state, Halo& halo, Collectives& collectives, StageTimers& timers);
// Critical time step estimate (MODELS.md g.1, PFC rule) from the current candidate pairs and wall
// entries: min over bodies of sqrt(m / k_tran) and sqrt(I / k_rot); global (exact min).
double estimate_critical_dt(const State& state, Collectives& collectives);
// The body that sets that estimate (the lowest gid among equals), for the user: which body, of
// which material, and whether by its rotation. gid -1 when no body moves. Collective.
struct CriticalBody {
  std::int64_t gid = -1;
  bool rotation = false;
  int material = -1;
};
CriticalBody critical_body(const State& state, Collectives& collectives);

}  // namespace dem::core
