#include "cases/stage_loop.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "cases/case_builder.hpp"
#include "cases/checkpointing.hpp"
#include "cases/fabric_measure.hpp"
#include "cases/footing_report.hpp"
#include "cases/report_helpers.hpp"
#include "cases/report_rows.hpp"
#include "cases/selections.hpp"
#include "cases/snapshots.hpp"
#include "core/density_scaling.hpp"
#include "core/forces.hpp"
#include "core/integrator.hpp"

namespace dem::cases {

namespace {

using Clock = std::chrono::steady_clock;

// The stage's settings: what a restart in the middle of the stage sets again.
void apply_stage_settings(RunContext& run, std::size_t index) {
  const io::StageConfig& stage = run.config.stages[index];
  core::State& s = run.state;
  s.materials = stage_materials(run.config, stage);
  s.laws.build(s.materials, s.pair_overrides);
  s.local_damping_override = stage.local_damping.value_or(-1.0);
  s.gravity = stage.gravity.value_or(run.config.gravity);
  s.quench = stage.quench;
  // Servo-controlled walls of this stage (the others: none); what they act on is reduced every
  // step (core::advance), the full reactions only for output (series, summary).
  s.servos.assign(s.walls.size(), core::WallServo{});
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (const auto it = stage.wall_servos.find(s.walls[w].name); it != stage.wall_servos.end())
      s.servos[w] = it->second;
  s.wall_reactions_every_step = false;
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const bool active = wall_active_in_stage(run.config, static_cast<int>(index), w);
    if (active != s.walls[w].active) s.force_rebuild = true;  // its contacts appear or go
    s.walls[w].active = active;
  }
}

// Whether a body belongs to one of the named [[bodies]] groups.
std::function<bool(core::Gid)> in_groups(const RunContext& run, const std::vector<std::string>& names) {
  if (names.empty() || !run.group_gids) return {};
  std::vector<std::pair<core::Gid, core::Gid>> ranges;
  for (const std::string& name : names)
    for (std::size_t k = 0; k < run.config.bodies.size(); ++k)
      if (run.config.bodies[k].name == name) ranges.push_back((*run.group_gids)[k]);
  return [ranges](core::Gid g) {
    for (const auto& [first, last] : ranges)
      if (g >= first && g < last) return true;
    return false;
  };
}

// [stages.walls.NAME] place_above: the mesh wall moves along z until its lowest point is `gap`
// above the highest pebble under its plan (global max: the same on any rank count).
void place_above_bed(RunContext& run, std::size_t index, const std::string& name, double gap) {
  core::State& s = run.state;
  core::Wall& wall = s.walls[static_cast<std::size_t>(wall_index(s, name))];
  const std::size_t n = s.pebbles.n_owned;
  const double top = run.collectives.max(core::highest_pebble_top_under(
      wall, std::span(s.pebbles.x.data(), n), std::span(s.pebbles.r.data(), n)));
  if (!std::isfinite(top))
    throw core::InputError(core::str(run.config.file, ": stage '", run.config.stages[index].name,
                                     "': wall '", name, "' has place_above but no body lies under it"));
  wall.origin.z() = top + gap - wall.mesh->box_min.z();
}

// What happens once as the stage begins: the stage's density scaling, wall velocities, actions
// on bodies, clump replacement, a rebuild. (A restart in the stage finds the velocities in the
// checkpoint: a servo may have changed them since.)
void begin_stage(RunContext& run, std::size_t index) {
  const io::StageConfig& stage = run.config.stages[index];
  core::State& s = run.state;
  if (run.pending)
    for (const PendingGroup& g : *run.pending)
      if (g.stage == static_cast<int>(index)) insert_group(s, g, run.collectives.rank() == 0);
  // A stage's mass_scale (or the config's, after a stage that changed it) takes effect now.
  core::match_inertia_to_materials(s.bodies, s.templates, s.materials);
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const auto it = stage.wall_velocities.find(s.walls[w].name);
    s.walls[w].velocity = it != stage.wall_velocities.end() ? it->second
                                                            : run.config.walls[w].velocity;
    if (stage.wall_servos.count(s.walls[w].name) == 0)
      s.walls[w].radial_velocity = run.config.walls[w].radial_velocity;
  }
  for (const auto& [name, gap] : stage.wall_place_above) place_above_bed(run, index, name, gap);
  apply_selection_actions(s, run.selections, stage);
  if (!stage.replace.template_name.empty())
    core::replace_spheres_with_clumps(s, template_id(s, stage.replace.template_name),
                                      clump_match(stage.replace), stage.replace.seed, 0,
                                      in_groups(run, stage.replace.of));
  s.force_rebuild = true;  // stiffness may have changed: renew lists and the time step estimate
  // Where the travel of this and later stages' stop_wall_travel counts from (placed walls are
  // where they start).
  for (std::size_t k = index; k < run.config.stages.size(); ++k) {
    const io::StageConfig& later = run.config.stages[k];
    const std::size_t from = later.stop_travel_since >= 0 ? static_cast<std::size_t>(later.stop_travel_since) : k;
    if (later.stop_travel_wall >= 0 && from == index)
      run.travel_from[static_cast<std::int64_t>(k)] = s.walls[later.stop_travel_wall].origin;
  }
}

// Walls whose stage velocity rises smoothly: v(t) = v 1/2 (1 - cos(pi t / T)) for t < T (t: time
// in the stage at the start of the step), so a shear box starts without a jolt (paper 2.2).
struct WallRamp {
  std::size_t wall;
  core::Vec3 velocity;
  double time;
};

std::vector<WallRamp> wall_ramps(const core::State& s, const io::StageConfig& stage) {
  std::vector<WallRamp> out;
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (const auto it = stage.wall_ramps.find(s.walls[w].name); it != stage.wall_ramps.end())
      out.push_back({w, stage.wall_velocities.at(it->first), it->second});
  return out;
}

void apply_ramps(core::State& s, const std::vector<WallRamp>& ramps, double stage_time) {
  for (const WallRamp& r : ramps) {
    const double f = stage_time < r.time ? 0.5 * (1.0 - std::cos(std::numbers::pi * stage_time / r.time)) : 1.0;
    s.walls[r.wall].velocity = f * r.velocity;
  }
}

// The direct shear report's fabric moments: when the slide of its lower box first reaches each
// of fabric_at (in the shear stage), the fabric of the region, and a snapshot (Fig 8 a-c).
struct FabricWatch {
  int wall = -1;
  core::Vec3 start = core::Vec3::Zero();
};

FabricWatch fabric_watch(const RunContext& run, std::size_t stage) {
  const io::ReportConfig& r = run.config.report;
  FabricWatch f;
  if (r.kind != "direct_shear" || !r.fabric_region || static_cast<int>(stage) != r.shear_stage)
    return f;
  for (std::size_t w = 0; w < run.config.walls.size(); ++w)
    if (run.config.walls[w].name == r.fabric_wall) f.wall = static_cast<int>(w), f.start = run.config.walls[w].point;
  return f;
}

void record_fabric(RunContext& run, const FabricWatch& f) {
  if (f.wall < 0) return;
  const io::ReportConfig& r = run.config.report;
  const double slide = (run.state.walls[f.wall].origin - f.start).norm();
  while (run.fabric_events.size() < r.fabric_at.size() &&
         slide >= r.fabric_at[run.fabric_events.size()]) {
    const double at = r.fabric_at[run.fabric_events.size()];
    nlohmann::json ev = measure_fabric(run.state, *r.fabric_region, run.collectives);
    ev["label"] = core::str(at * 1e3, " mm");
    ev["at_mm"] = at * 1e3;
    ev["slide_mm"] = slide * 1e3;
    ev["step"] = run.state.step;
    ev["time"] = run.state.time;
    run.fabric_events.push_back(std::move(ev));
    if (run.snapshots) write_snapshot(run);
  }
}

// A row of the reports' series (only when the case has a report); the wall reactions of this
// step are reduced already. Not twice for one step (a stage's end may fall on a series row).
void record_report_row(RunContext& run, std::size_t stage,
                       const std::vector<SelectionMeasure>* measures = nullptr) {
  if (run.config.report.kind.empty()) return;
  if (!run.report_rows.empty() && run.report_rows.back()[ReportRowLayout::kTime] == run.state.time &&
      run.report_rows.back()[ReportRowLayout::kStage] == static_cast<double>(stage))
    return;
  run.report_rows.push_back(report_row(run.state, run.selections, static_cast<int>(stage),
                                       run.collectives, measures));
}

void write_series_row(RunContext& run, const core::Measures& m,
                      const std::vector<SelectionMeasure>& selections) {
  const core::State& s = run.state;
  std::vector<double> row{static_cast<double>(s.step), s.time, s.dt, m.kinetic_energy,
                          m.unbalanced_ratio, m.mean_contact_force, m.max_contact_force,
                          static_cast<double>(m.contacts), static_cast<double>(m.wall_contacts),
                          m.coordination, m.imbalance, m.rms_speed};
  for (const core::Wall& w : s.walls) {
    for (int c = 0; c < 3; ++c) row.push_back(w.force[c]);
    row.push_back(w.normal_force);
    for (int c = 0; c < 3; ++c) row.push_back(w.origin[c]);
    if (w.kind == core::WallKind::kCylinder) row.push_back(w.radius);
  }
  for (const SelectionMeasure& sm : selections)
    for (const core::Vec3* v : {&sm.force, &sm.mean_x})
      for (int c = 0; c < 3; ++c) row.push_back((*v)[c]);
  run.series.row(row);
}

// steps_now: steps of the stage in this job (a restarted job continues a stage); seconds: its wall.
void print_progress(const RunContext& run, const io::StageConfig& stage, std::int64_t steps,
                    std::int64_t steps_now, double stage_time, double seconds, double ratio) {
  const double rate = seconds > 0.0 ? steps_now / seconds : 0.0;
  double fraction = 0.0;
  if (stage.max_steps > 0) fraction = std::max(fraction, double(steps) / stage.max_steps);
  if (stage.max_time > 0.0) fraction = std::max(fraction, stage_time / stage.max_time);
  const double eta = rate > 0.0 && fraction > 0.0 ? steps * (1.0 - fraction) / fraction / rate : 0.0;
  std::printf("[%s] step %lld  t = %.6g s  %.0f steps/s  ratio %.3g  ETA %.0f s (upper bound)\n",
              stage.name.c_str(), static_cast<long long>(run.state.step), run.state.time, rate,
              ratio, eta);
  std::fflush(stdout);
}

}  // namespace

std::vector<std::string> series_columns(const core::State& s,
                                        const std::vector<Selection>& selections) {
  std::vector<std::string> c{"step", "time", "dt", "kinetic_energy", "unbalanced_ratio",
                             "mean_contact_force", "max_contact_force", "contacts",
                             "wall_contacts", "coordination", "imbalance", "rms_speed"};
  for (const core::Wall& w : s.walls) {
    for (const char* col : {"_fx", "_fy", "_fz", "_fn", "_x", "_y", "_z"}) c.push_back(w.name + col);
    if (w.kind == core::WallKind::kCylinder) c.push_back(w.name + "_radius");
  }
  for (const Selection& sel : selections)
    for (const char* col : {"_fx", "_fy", "_fz", "_x", "_y", "_z"}) c.push_back(sel.name + col);
  return c;
}

StageResult run_stage(RunContext& run, std::size_t index, const StageResult* resume) {
  const io::StageConfig& stage = run.config.stages[index];
  core::State& s = run.state;
  apply_stage_settings(run, index);
  if (!resume) begin_stage(run, index);
  if (!resume && run.config.report.kind == "footing" &&
      static_cast<int>(index) == run.config.report.load_stage) {
    run.report_reference = footing_poses(run.config, run.selections, s, run.collectives);
    if (run.snapshots) write_snapshot(run);  // the bed as loading begins (Fig 16 maps against it)
  }
  if (run.report_rows.empty() && !run.config.report.kind.empty()) {  // the initial state, once
    core::reduce_wall_reactions(s, run.collectives);
    record_report_row(run, index);
  }
  StageResult result;
  result.name = stage.name;
  if (resume) {
    result.steps = resume->steps;
    result.time = resume->time;
    result.rest_window = resume->rest_window;
    result.rest_mark = resume->rest_mark;
  }
  // Where this stage's stop_wall_travel counts from (set as its `since` stage began; missing
  // after a restart from a file older than the key: from here).
  const core::Vec3 travel_start =
      stage.stop_travel_wall < 0 ? core::Vec3::Zero()
                                 : run.travel_from.emplace(static_cast<std::int64_t>(index),
                                                           s.walls[stage.stop_travel_wall].origin).first->second;
  const double wall_before = resume ? resume->wall_seconds : 0.0;
  const auto start = Clock::now();
  auto last_print = start;
  const io::OutputConfig& out = run.config.output;
  double ratio = std::numeric_limits<double>::infinity();
  const std::vector<WallRamp> ramps = wall_ramps(s, stage);
  const FabricWatch fabric = fabric_watch(run, index);
  for (;;) {
    apply_ramps(s, ramps, result.time);
    core::advance(s, run.halo, run.collectives, run.timers);
    ++result.steps;
    result.time += s.dt;
    const bool series_due = s.step % out.series_interval == 0;
    const bool check_due = (stage.stop_ratio > 0.0 || stage.stop_speed > 0.0) &&
                           result.steps >= stage.min_steps && result.time >= stage.min_time &&
                           result.steps % stage.check_interval == 0;
    if (series_due || check_due) {
      const core::Measures m = core::measure(s, run.collectives);
      ratio = m.unbalanced_ratio;
      if (series_due) {
        core::reduce_wall_reactions(s, run.collectives);  // this step's slot forces are still held
        // Measured once for both (an exact reduction).
        const std::vector<SelectionMeasure> sm = measure_selections(s, run.selections, run.collectives);
        write_series_row(run, m, sm);
        record_report_row(run, index, &sm);
      }
      if (check_due && stage.stop_ratio > 0.0 && m.unbalanced_ratio <= stage.stop_ratio) {
        result.end_reason = "stop_ratio";
        break;
      }
      if (check_due && stage.stop_speed > 0.0 && m.rms_speed <= stage.stop_speed) {
        result.end_reason = "stop_speed";
        break;
      }
    }
    if (stage.stop_wall >= 0 && result.steps % stage.check_interval == 0) {
      if (!series_due) core::reduce_wall_reactions(s, run.collectives);
      if (s.walls[stage.stop_wall].normal_force / stage.stop_area >= stage.stop_stress) {
        result.end_reason = "stop_wall_stress";
        break;
      }
    }
    if (stage.rest_wall >= 0) {
      // At the first step of each window, compare with the mark of the window before.
      const auto window = static_cast<std::int64_t>(std::floor(result.time / stage.rest_time));
      if (window > result.rest_window) {
        const core::Vec3& x = s.walls[stage.rest_wall].origin;
        const bool rested = result.rest_window >= 0 && result.steps >= stage.min_steps &&
                            result.time >= stage.min_time &&
                            (x - result.rest_mark).norm() < stage.rest_distance;
        result.rest_window = window;
        result.rest_mark = x;
        if (rested) {
          result.end_reason = "stop_wall_rest";
          break;
        }
      }
    }
    if (stage.stop_travel_wall >= 0 && result.steps % stage.check_interval == 0 &&
        (s.walls[stage.stop_travel_wall].origin - travel_start).norm() >= stage.stop_travel) {
      result.end_reason = "stop_wall_travel";  // wall positions are the same on every rank
      break;
    }
    if (out.snapshot_interval > 0 && s.step % out.snapshot_interval == 0) write_snapshot(run);
    record_fabric(run, fabric);
    if (stage.max_steps > 0 && result.steps >= stage.max_steps) {
      result.end_reason = "max_steps";
      break;
    }
    if (stage.max_time > 0.0 && result.time >= stage.max_time) {
      result.end_reason = "max_time";
      break;
    }
    if (run.checkpoints) {
      const auto action = run.checkpoints->after_step(s, run.collectives);
      if (action != CheckpointControl::Action::kNone) {
        result.wall_seconds =
            wall_before + std::chrono::duration<double>(Clock::now() - start).count();
        run.checkpoints->write(run, index, &result);
        if (action == CheckpointControl::Action::kWriteAndStop) {
          result.end_reason = "interrupted";
          return result;
        }
      }
    }
    if (run.verbose) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_print).count() >= out.progress_seconds) {
        print_progress(run, stage, result.steps, result.steps - (resume ? resume->steps : 0),
                       result.time, std::chrono::duration<double>(now - start).count(), ratio);
        last_print = now;
      }
    }
  }
  result.wall_seconds = wall_before + std::chrono::duration<double>(Clock::now() - start).count();
  if (s.quench) core::bring_to_rest(s.bodies);  // the next stage starts from rest
  core::reduce_wall_reactions(s, run.collectives);
  record_report_row(run, index);
  result.final = core::measure(s, run.collectives);
  run.series.flush();
  return result;
}

}  // namespace dem::cases
