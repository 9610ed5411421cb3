#include "cases/run_case.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cases/case_builder.hpp"
#include "cases/checkpointing.hpp"
#include "cases/report_rows.hpp"
#include "cases/reports.hpp"
#include "cases/stage_loop.hpp"
#include "cases/snapshots.hpp"
#include "cases/step_trace.hpp"
#include "cases/summary.hpp"
#include "io/case_config.hpp"
#include "io/checkpoint.hpp"
#include "parallel/mpi_collectives.hpp"
#include "parallel/mpi_halo.hpp"
#include "parallel/single_rank_halo.hpp"

namespace dem::cases {

using core::InputError;
using core::str;

namespace {

// One rank: no halo traffic at all. More: blocks partitioned by METIS, ghosts and migration.
// The ghost reach must hold for the whole run: spheres a stage will replace by clumps count with
// the bounding radius they will have.
double planned_reach(const io::CaseConfig& c, const core::State& s,
                     const std::vector<PendingGroup>& pending, core::Collectives& col) {
  double growth = 0.0;  // bounding radius of the replacing clump per unit sphere radius
  for (const io::StageConfig& stage : c.stages) {
    if (stage.replace.template_name.empty()) continue;
    const core::ClumpTemplate& t = s.templates[template_id(s, stage.replace.template_name)];
    growth = std::max(growth, core::replacement_scale(t, clump_match(stage.replace), 1.0) *
                                  t.bounding_radius);
  }
  double r_max = 0.0, bound_later = 0.0;  // spheres to be replaced; bodies inserted later
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (s.bodies.tmpl[b] == core::kSphereTemplate) r_max = std::max(r_max, s.bodies.scale[b]);
  for (const PendingGroup& g : pending)
    for (std::size_t b = 0; b < g.bodies.size(); ++b) {
      if (g.bodies.tmpl[b] == core::kSphereTemplate) r_max = std::max(r_max, g.bodies.scale[b]);
      bound_later = std::max(bound_later, g.bodies.scale[b] * s.templates[g.bodies.tmpl[b]].bounding_radius);
    }
  return std::max({par::interaction_reach(s, col), 2.0 * col.max(r_max * growth) + s.skin,
                   2.0 * col.max(bound_later) + s.skin});
}

// Where the bodies inserted later will be: the blocks must cover them.
std::vector<core::Vec3> pending_positions(const std::vector<PendingGroup>& pending) {
  std::vector<core::Vec3> out;
  for (const PendingGroup& g : pending) out.insert(out.end(), g.bodies.x.begin(), g.bodies.x.end());
  return out;
}

// extra_reach: a restarted run's first lists need one skin more (core::rebuild_for_restart).
std::unique_ptr<core::Halo> make_halo(MPI_Comm comm, core::Collectives& col,
                                      const io::CaseConfig& c, const core::State& state,
                                      const std::vector<PendingGroup>& pending, double extra_reach) {
  if (col.size() == 1) return std::make_unique<par::SingleRankHalo>();
  const io::DecompositionConfig& d = c.decomposition;
  const double reach = planned_reach(c, state, pending, col) + extra_reach;
  par::InitialSplit split = par::InitialSplit::metis(d.cost);
  if (d.method == "slabs") split = par::InitialSplit::slabs(d.slab_axis);
  if (d.method == "bricks") split = par::InitialSplit::bricks();
  // A forced split stays as it is.
  par::RebalancePolicy rebalance;
  if (d.method == "metis")
    rebalance = {d.rebalance_threshold, d.time_rebalance_threshold, d.time_rebalance_window, d.cost};
  try {
    return std::make_unique<par::MpiHalo>(
        comm, par::initial_partition(comm, state, reach, split, pending_positions(pending)), reach,
        rebalance);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const core::InvariantError*>(&e)) throw;
    throw InputError(str("cannot decompose the domain over ", col.size(), " ranks: ", e.what()));
  }
}

// Builds and validates everything a run needs; throws InputError before any output exists.
struct Prepared {
  io::CaseConfig config;
  core::State state;
  std::unique_ptr<core::Halo> halo;
  BuildOutputs built;  // templates, selections, groups held back, group gids
  std::filesystem::path out;
  bool restarted = false;
  std::filesystem::path checkpoint;  // the file restarted from
  io::CaseProgress progress;         // of the checkpoint
  double read_seconds = 0.0;         // of the checkpoint, by this rank
  std::vector<std::string> warnings;
};

// The last stage whose set-up has run at the checkpoint (-1: none): the stage in progress, or
// the one before it when the checkpoint was written as that one ended.
int last_stage_begun(const io::CaseProgress& progress) {
  return static_cast<int>(progress.stage) - (progress.stage_steps > 0 ? 0 : 1);
}

// Replaces the state built from the config by the checkpoint's.
void restore(Prepared& p, const RunOptions& o, core::Collectives& col,
             core::RebuildReference& reference) {
  p.checkpoint = o.restart == "latest" ? io::latest_checkpoint(p.out / "checkpoints")
                                       : std::filesystem::path(o.restart);
  io::CheckpointExpectation expect{p.config.name, p.config.config_hash, o.allow_config_change,
                                   {}, col.rank() == 0};
  for (const io::StageConfig& st : p.config.stages) expect.stage_names.push_back(st.name);
  const auto start = std::chrono::steady_clock::now();
  p.progress = io::read_checkpoint(p.checkpoint, expect, p.state, reference, p.warnings);
  p.read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Selections by name. A changed config (--allow-config-change) may drop selections, e.g. a
  // bed without its sheet continuing from the checkpoint of the bed with it, but not add any:
  // the members of a selection are recorded as its bodies enter.
  std::vector<std::string> names;
  for (const Selection& sel : p.built.selections) names.push_back(sel.name);
  const std::vector<std::string>& saved = p.progress.selection_names;
  if (names != saved && !o.allow_config_change)
    throw InputError(str("checkpoint ", p.checkpoint.string(),
                         ": its selections differ from the config's"));
  for (std::size_t k = 0; k < p.built.selections.size(); ++k) {
    const auto it = std::find(saved.begin(), saved.end(), names[k]);
    if (it == saved.end())
      throw InputError(str("checkpoint ", p.checkpoint.string(), ": it has no selection '",
                           names[k], "' of the config (a changed config may drop selections, ",
                           "not add them)"));
    const auto& gids = p.progress.selection_gids[it - saved.begin()];
    p.built.selections[k].gids.assign(gids.begin(), gids.end());
  }
  for (const std::string& name : saved)
    if (std::find(names.begin(), names.end(), name) == names.end())
      p.warnings.push_back(str("checkpoint ", p.checkpoint.string(), ": its selection '", name,
                               "' is not in the config and is dropped"));
  try {
    if (!nlohmann::json::parse(p.progress.report_events).is_array())
      throw InputError(str("checkpoint ", p.checkpoint.string(),
                           ": /case attribute report_events is not a JSON array"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(str("checkpoint ", p.checkpoint.string(),
                         ": /case attribute report_events is not JSON (", e.what(), ")"));
  }
  // Report rows of another layout (a config with other selections, under
  // --allow-config-change) cannot continue: they are dropped, and the report starts here.
  const int width = report_row_layout(p.state, p.built.selections).width();
  for (const auto& row : p.progress.report_rows)
    if (static_cast<int>(row.size()) != width) {
      if (!o.allow_config_change)
        throw InputError(str("checkpoint ", p.checkpoint.string(), ": its report rows have ",
                             row.size(), " values, this case's have ", width));
      p.warnings.push_back(str("checkpoint ", p.checkpoint.string(), ": its ",
                               p.progress.report_rows.size(), " report rows have ", row.size(),
                               " values, this case's have ", width,
                               ": dropped, the report starts at the restart"));
      p.progress.report_rows.clear();
      break;
    }
  // Masses come from the checkpoint: a config whose density or mass_scale differs would pull
  // with one weight and move with another (allowed config changes must not touch them). They
  // are those of the last stage begun, whose materials may scale them (stage `mass_scale`).
  const int begun = last_stage_begun(p.progress);
  const std::vector<core::Material> materials =
      begun >= 0 ? stage_materials(p.config, p.config.stages[static_cast<std::size_t>(begun)])
                 : p.config.materials;
  const core::BodyStore& bd = p.state.bodies;
  for (std::size_t b = 0; b < bd.size(); ++b) {
    const double rho = materials[bd.material[b]].inertial_density();
    const double expected = core::body_mass(p.state.templates[bd.tmpl[b]], rho, bd.scale[b]).mass;
    if (std::fabs(bd.mass[b] - expected) > 1e-9 * expected)
      throw InputError(str("checkpoint ", p.checkpoint.string(), ": body ", bd.gid[b], " has mass ",
                           bd.mass[b], " kg, its material gives ", expected,
                           " kg: a restart cannot change a density or mass_scale"));
  }
  p.restarted = true;
}

Prepared prepare(const RunOptions& o, MPI_Comm comm, core::Collectives& col) {
  if (!o.out_dir.empty() && std::filesystem::exists(o.out_dir) &&
      !std::filesystem::is_directory(o.out_dir))
    throw InputError(str("--out ", o.out_dir, ": exists and is not a directory"));
  Prepared p;
  p.config = io::read_case_config(o.config_path, o.overrides);
  p.out = o.out_dir.empty() ? "out/" + p.config.name : o.out_dir;
  p.state = build_state(p.config, &p.built);
  core::RebuildReference reference;
  if (!o.restart.empty()) {
    restore(p, o, col, reference);
    // Groups of stages that have begun are in the checkpoint already.
    const int begun = last_stage_begun(p.progress);
    std::erase_if(p.built.pending, [&](const PendingGroup& g) { return g.stage <= begun; });
    // Walls switched by the stages so far, before the first lists are made (a switch later
    // would force a rebuild, and a new time step, that the uninterrupted run did not have).
    for (std::size_t w = 0; w < p.state.walls.size(); ++w)
      p.state.walls[w].active = wall_active_in_stage(p.config, begun, w);
  }
  p.halo = make_halo(comm, col, p.config, p.state, p.built.pending, p.restarted ? p.state.skin : 0.0);
  if (p.restarted) {
    core::rebuild_for_restart(p.state, *p.halo, col, reference);
    return p;
  }
  core::rebuild(p.state, *p.halo, col);
  if (!p.config.dt_auto && p.config.dt > p.state.dt_critical && !p.config.allow_dt_above_critical)
    throw InputError(str(p.config.dt_where, ": key 'numerics.dt' = ", p.config.dt,
                         ": exceeds the critical time step estimate ", p.state.dt_critical,
                         " s (PFC rule sqrt(m/k) over the initial contacts); lower it, use "
                         "dt = \"auto\", or set numerics.allow_dt_above_critical = true"));
  return p;
}

// Rank 0, before the run writes anything: results of an earlier run in the folder go (a fresh
// run also removes its checkpoints, which no longer match what the folder will hold).
void clear_old_outputs(const Prepared& p, bool verbose) {
  namespace fs = std::filesystem;
  fs::create_directories(p.out);
  // A summary of an earlier run must not sit next to this run's series (it is rewritten at the
  // end, atomically); the done marker likewise.
  fs::remove(p.out / "summary.json");
  fs::remove(p.out / "done");
  const fs::path dir = p.out / "checkpoints";
  if (p.restarted || !fs::is_directory(dir)) return;
  int removed = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("checkpoint_", 0) == 0 || e.path().filename() == "latest")
      removed += fs::remove(e.path()) ? 1 : 0;
  if (verbose && removed > 0)
    std::printf("starting afresh: removed %d checkpoint file(s) of an earlier run from %s "
                "(use --restart latest to continue a run instead)\n",
                removed, dir.string().c_str());
}

// The snapshots the interrupted run had written up to its checkpoint, where they still are.
std::vector<io::SnapshotEntry> surviving_snapshots(const Prepared& p) {
  std::vector<io::SnapshotEntry> kept;
  for (const io::SnapshotEntry& e : p.progress.snapshots)
    if (e.step <= p.state.step && std::filesystem::is_regular_file(p.out / e.file)) kept.push_back(e);
  return kept;
}

// Whether stage `stage` ending as r ends the whole run (its end_run_on).
bool ends_run(const io::StageConfig& stage, const std::string& end_reason) {
  return std::find(stage.end_run_on.begin(), stage.end_run_on.end(), end_reason) != stage.end_run_on.end();
}

// Rank 0 (even with --quiet): where the checkpoint is and how to continue.
// The job's end before the case's (collective): where the checkpoint is, how to continue, and
// where this job's time went.
void print_stop(const RunContext& run, const RunOptions& o, const CheckpointControl& checkpoints,
                const std::string& stage) {
  const nlohmann::json timers = timer_table(run.timers, run.collectives);
  if (run.collectives.rank() != 0) return;
  if (run.verbose) print_timers(timers);
  const io::CheckpointWritten& w = checkpoints.last_written();
  std::printf("dem: checkpoint written at step %lld (stage '%s') because of %s: %s "
              "(%.1f MB in %.3f s)\n"
              "dem: continue with: dem run %s --out %s --restart latest\n",
              static_cast<long long>(run.state.step), stage.c_str(),
              checkpoints.stop_reason().c_str(), w.path.string().c_str(), w.bytes / 1e6,
              w.seconds, o.config_path.c_str(), checkpoints.dir().parent_path().string().c_str());
  std::fflush(stdout);
}

}  // namespace

void check_case(const RunOptions& o, MPI_Comm comm) {
  par::MpiCollectives col(comm);
  Prepared p = prepare(o, comm, col);
  const std::int64_t bodies = col.sum(static_cast<std::int64_t>(p.state.bodies.n_owned));
  if (col.rank() == 0) {
    std::printf("%s: valid\n", o.config_path.c_str());
    nlohmann::json j = resolved_parameters(p.config, p.state, bodies);
    j["templates"] = templates_json(p.built.templates);
    std::printf("%s\n", j.dump(2).c_str());
  }
}

void run_case(const RunOptions& o, MPI_Comm comm) {
  const auto start = std::chrono::steady_clock::now();
  install_checkpoint_signals();
  par::MpiCollectives col(comm);
  Prepared p = prepare(o, comm, col);
  core::Halo& halo = *p.halo;
  const bool root = col.rank() == 0;
  const bool verbose = root && !o.quiet;
  const std::filesystem::path& out = p.out;
  if (root) {
    clear_old_outputs(p, verbose);
    for (const std::string& w : p.warnings) std::fprintf(stderr, "dem: warning: %s\n", w.c_str());
  }
  MPI_Barrier(comm);

  io::SeriesWriter series;
  const std::vector<std::string> columns = series_columns(p.state, p.built.selections);
  if (p.restarted) {
    const std::string note = series.resume(out / "series.csv", columns, root, p.state.step);
    if (root && !note.empty()) std::fprintf(stderr, "dem: warning: %s\n", note.c_str());
  } else {
    series.open(out / "series.csv", columns, root);
  }
  std::unique_ptr<io::SnapshotWriter> snapshots;
  if (p.config.output.snapshots) {
    snapshots = std::make_unique<io::SnapshotWriter>(comm, out);
    if (p.restarted) snapshots->adopt_existing(surviving_snapshots(p));
  }
  CheckpointControl checkpoints(p.config.output, {o.walltime, o.stop_at_step}, out / "checkpoints",
                                start);
  core::StageTimers timers;
  timers.trace = o.step_trace;
  const std::int64_t bodies = col.sum(static_cast<std::int64_t>(p.state.bodies.n_owned));
  RunContext run{comm, p.config, p.state, halo, col, timers, series, snapshots.get(), verbose,
                 p.built.selections, {}, {}, &checkpoints, {}, 0.0, 1, &p.built.pending,
                 &p.built.group_gids, {}, {}};
  if (p.restarted) {
    run.report_rows = p.progress.report_rows;
    run.report_reference = p.progress.report_reference;
    for (std::size_t i = 0; i + 3 < p.progress.travel_from.size(); i += 4)
      run.travel_from[static_cast<std::int64_t>(p.progress.travel_from[i])] =
          core::Vec3(p.progress.travel_from[i + 1], p.progress.travel_from[i + 2], p.progress.travel_from[i + 3]);
    for (const nlohmann::json& ev : nlohmann::json::parse(p.progress.report_events))
      run.fabric_events.push_back(ev);
    for (const io::CompletedStage& c : p.progress.completed)
      run.completed.push_back({c.name, c.steps, c.time, c.wall_seconds, c.end_reason, c.final});
    run.wall_seconds_before = p.progress.wall_seconds;
    run.jobs = p.progress.jobs + 1;
  }
  const core::CriticalBody critical = core::critical_body(p.state, col);  // collective: every rank
  if (run.verbose) {
    std::printf("case %s: %lld bodies, %zu walls, %zu stages, dt %.4g s (critical %.4g s), %d rank(s)\n",
                p.config.name.c_str(), static_cast<long long>(bodies), p.state.walls.size(),
                p.config.stages.size(), p.state.dt, p.state.dt_critical, col.size());
    if (critical.gid >= 0)  // why the step is what it is (MODELS.md g.1)
      std::printf("  the critical step is set by body %lld (%s) in %s\n",
                  static_cast<long long>(critical.gid), p.config.materials[critical.material].name.c_str(),
                  critical.rotation ? "rotation" : "translation");
  }
  if (run.verbose && !p.built.pending.empty()) {
    std::size_t later = 0;
    for (const PendingGroup& g : p.built.pending) later += g.bodies.size();
    std::printf("  %zu more bodies in %zu group(s) enter at later stages (the time step is set as they do)\n",
                later, p.built.pending.size());
  }
  if (run.verbose && p.restarted)
    std::printf("restarted from %s (%.1f MB read in %.3f s): step %lld, t = %.6g s, stage %lld "
                "'%s' (%lld steps done), job %lld\n",
                p.checkpoint.string().c_str(), std::filesystem::file_size(p.checkpoint) / 1e6,
                p.read_seconds, static_cast<long long>(p.state.step), p.state.time,
                static_cast<long long>(p.progress.stage), p.progress.stage_name.c_str(),
                static_cast<long long>(p.progress.stage_steps), static_cast<long long>(run.jobs));
  if (run.verbose && !p.restarted)
    for (const TemplateReport& r : p.built.templates)
      std::printf("template %s (%s): %d pebbles, union/mass volume %.4f, max surface deviation "
                  "%.3g of the equivalent radius, built in %.2f s\n",
                  r.name.c_str(), r.source.c_str(), r.pebbles, r.union_volume / r.mass_volume,
                  r.max_surface_deviation_relative, r.seconds);
  if (!p.restarted) write_snapshot(run);
  std::size_t first = p.restarted ? static_cast<std::size_t>(p.progress.stage) : 0;
  // A checkpoint written as a run-ending stage ended: nothing is left to run.
  if (first > 0 && !run.completed.empty() && first - 1 < p.config.stages.size() &&
      ends_run(p.config.stages[first - 1], run.completed.back().end_reason))
    first = p.config.stages.size();
  for (std::size_t k = first; k < p.config.stages.size(); ++k) {
    StageResult resume;
    const bool resuming = p.restarted && k == first && p.progress.stage_steps > 0;
    if (resuming) {
      resume = {p.progress.stage_name, p.progress.stage_steps, p.progress.stage_time,
                p.progress.stage_wall_seconds, "", {}};
      if (const std::vector<double>& m = p.progress.stage_rest_mark; m.size() == 4) {
        resume.rest_window = static_cast<std::int64_t>(m[0]);
        resume.rest_mark = core::Vec3(m[1], m[2], m[3]);
      }
    }
    const StageResult r = run_stage(run, k, resuming ? &resume : nullptr);
    if (r.end_reason == "interrupted") {
      print_stop(run, o, checkpoints, r.name);
      return;
    }
    run.completed.push_back(r);
    if (run.verbose)
      std::printf("[%s] done: %lld steps, %.6g s simulated, %.2f s wall, ended by %s, ratio %.3g\n",
                  r.name.c_str(), static_cast<long long>(r.steps), r.time, r.wall_seconds,
                  r.end_reason.c_str(), r.final.unbalanced_ratio);
    if (run.verbose) std::fflush(stdout);
    // The step that ended the stage may also be one to checkpoint or stop at (run_stage breaks
    // before asking): the checkpoint then begins the next stage.
    const auto action = checkpoints.after_step(p.state, col);
    if (action != CheckpointControl::Action::kNone || p.config.output.checkpoint_at_stage_end)
      checkpoints.write(run, k + 1, nullptr);
    if (action == CheckpointControl::Action::kWriteAndStop) {
      print_stop(run, o, checkpoints, r.name);
      return;
    }
    if (ends_run(p.config.stages[k], r.end_reason)) {
      if (run.verbose)
        std::printf("[%s] ended by %s: the run ends here (end_run_on); %zu later stage(s) not run\n",
                    r.name.c_str(), r.end_reason.c_str(), p.config.stages.size() - k - 1);
      break;
    }
  }
  write_snapshot(run);
  if (o.step_trace) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    write_step_trace(out, timers, rank);
  }
  const double wall_seconds =
      run.wall_seconds_before +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  const std::int64_t rss_kb = col.sum(usage.ru_maxrss);
  nlohmann::json summary = make_summary(p.config, p.state, run.completed, timers, col,
                                        wall_seconds, rss_kb, halo.stats());
  summary["jobs"] = run.jobs;
  summary["templates"] = templates_json(p.built.templates);
  add_bond_summary(summary, p.state, col);
  if (!p.config.report.kind.empty()) {
    FootingEnd footing;
    if (p.config.report.kind == "footing") {
      footing = footing_end(p.config, p.built.selections, p.state, col);
      for (const StageResult& r : run.completed) footing.stage_end_reasons.push_back(r.end_reason);
    }
    const nlohmann::json report = make_report(p.config, p.built.selections, p.state, run.report_rows,
                                              run.fabric_events, run.report_reference, &footing);
    summary["report"] = report;
    for (const auto& [key, value] : report.items())
      // The stable top-level keys: all but the curves and the per-box details.
      if (key.find("curve") == std::string::npos && key != "boxes") summary[key] = value;
    if (root) write_report_curve(out, report);
  }
  if (root) {
    io::write_json_atomically(out / "summary.json", summary);
    // The done marker (cluster/ job chains stop on it): the case finished, summary.json is final.
    io::write_json_atomically(out / "done", {{"state_hash", summary["state_hash"]},
                                             {"step", p.state.step}, {"jobs", run.jobs}});
    if (run.verbose) print_timer_table(summary);
  }
}

void print_checkpoint_info(const std::string& file, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) std::printf("%s", io::describe_checkpoint(file).c_str());
}

}  // namespace dem::cases
