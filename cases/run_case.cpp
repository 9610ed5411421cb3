#include "cases/run_case.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cases/case_builder.hpp"
#include "cases/reports.hpp"
#include "cases/stage_loop.hpp"
#include "cases/snapshots.hpp"
#include "cases/summary.hpp"
#include "io/case_config.hpp"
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
double planned_reach(const io::CaseConfig& c, const core::State& s, core::Collectives& col) {
  double growth = 0.0;  // bounding radius of the replacing clump per unit sphere radius
  for (const io::StageConfig& stage : c.stages) {
    if (stage.replace.template_name.empty()) continue;
    const core::ClumpTemplate& t = s.templates[template_id(s, stage.replace.template_name)];
    growth = std::max(growth, core::replacement_scale(t, clump_match(stage.replace), 1.0) *
                                  t.bounding_radius);
  }
  double r_max = 0.0;
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (s.bodies.tmpl[b] == core::kSphereTemplate) r_max = std::max(r_max, s.bodies.scale[b]);
  return std::max(par::interaction_reach(s, col), 2.0 * col.max(r_max * growth) + s.skin);
}

std::unique_ptr<core::Halo> make_halo(MPI_Comm comm, core::Collectives& col,
                                      const io::CaseConfig& c, const core::State& state) {
  if (col.size() == 1) return std::make_unique<par::SingleRankHalo>();
  const io::DecompositionConfig& d = c.decomposition;
  const double reach = planned_reach(c, state, col);
  par::InitialSplit split = par::InitialSplit::metis();
  if (d.method == "slabs") split = par::InitialSplit::slabs(d.slab_axis);
  if (d.method == "bricks") split = par::InitialSplit::bricks();
  // A forced split stays as it is.
  const double rebalance = d.method == "metis" ? d.rebalance_threshold : 0.0;
  try {
    return std::make_unique<par::MpiHalo>(
        comm, par::initial_partition(comm, state, reach, split), reach, rebalance);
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
  std::vector<TemplateReport> templates;
  std::vector<Selection> selections;
};

Prepared prepare(const RunOptions& o, MPI_Comm comm, core::Collectives& col) {
  if (!o.out_dir.empty() && std::filesystem::exists(o.out_dir) &&
      !std::filesystem::is_directory(o.out_dir))
    throw InputError(str("--out ", o.out_dir, ": exists and is not a directory"));
  Prepared p{io::read_case_config(o.config_path, o.overrides), {}, nullptr, {}, {}};
  p.state = build_state(p.config, &p.templates, &p.selections);
  p.halo = make_halo(comm, col, p.config, p.state);
  core::rebuild(p.state, *p.halo, col);
  if (!p.config.dt_auto && p.config.dt > p.state.dt_critical && !p.config.allow_dt_above_critical)
    throw InputError(str(p.config.dt_where, ": key 'numerics.dt' = ", p.config.dt,
                         ": exceeds the critical time step estimate ", p.state.dt_critical,
                         " s (PFC rule sqrt(m/k) over the initial contacts); lower it, use "
                         "dt = \"auto\", or set numerics.allow_dt_above_critical = true"));
  return p;
}

}  // namespace

void check_case(const RunOptions& o, MPI_Comm comm) {
  par::MpiCollectives col(comm);
  Prepared p = prepare(o, comm, col);
  const std::int64_t bodies = col.sum(static_cast<std::int64_t>(p.state.bodies.n_owned));
  if (col.rank() == 0) {
    std::printf("%s: valid\n", o.config_path.c_str());
    nlohmann::json j = resolved_parameters(p.config, p.state, bodies);
    j["templates"] = templates_json(p.templates);
    std::printf("%s\n", j.dump(2).c_str());
  }
}

void run_case(const RunOptions& o, MPI_Comm comm) {
  const auto start = std::chrono::steady_clock::now();
  par::MpiCollectives col(comm);
  Prepared p = prepare(o, comm, col);
  core::Halo& halo = *p.halo;
  const bool root = col.rank() == 0;
  const std::filesystem::path out = o.out_dir.empty() ? "out/" + p.config.name : o.out_dir;
  if (root) {
    std::filesystem::create_directories(out);
    // A summary of an earlier run must not sit next to this run's series (it is rewritten at
    // the end, atomically).
    std::filesystem::remove(out / "summary.json");
  }
  MPI_Barrier(comm);

  io::SeriesWriter series;
  series.open(out / "series.csv", series_columns(p.state, p.selections), root);
  std::unique_ptr<io::SnapshotWriter> snapshots;
  if (p.config.output.snapshots) snapshots = std::make_unique<io::SnapshotWriter>(comm, out);
  core::StageTimers timers;
  const std::int64_t bodies = col.sum(static_cast<std::int64_t>(p.state.bodies.n_owned));
  RunContext run{p.config, p.state, halo, col, timers, series, snapshots.get(), root && !o.quiet,
                 p.selections, {}};
  if (run.verbose)
    std::printf("case %s: %lld bodies, %zu walls, %zu stages, dt %.4g s (critical %.4g s), %d rank(s)\n",
                p.config.name.c_str(), static_cast<long long>(bodies), p.state.walls.size(),
                p.config.stages.size(), p.state.dt, p.state.dt_critical, col.size());
  if (run.verbose)
    for (const TemplateReport& r : p.templates)
      std::printf("template %s (%s): %d pebbles, union/mass volume %.4f, max surface deviation "
                  "%.3g of the equivalent radius, built in %.2f s\n",
                  r.name.c_str(), r.source.c_str(), r.pebbles, r.union_volume / r.mass_volume,
                  r.max_surface_deviation_relative, r.seconds);
  write_snapshot(run);
  std::vector<StageResult> results;
  for (const io::StageConfig& stage : p.config.stages) {
    results.push_back(run_stage(run, stage));
    const StageResult& r = results.back();
    if (run.verbose)
      std::printf("[%s] done: %lld steps, %.6g s simulated, %.2f s wall, ended by %s, ratio %.3g\n",
                  r.name.c_str(), static_cast<long long>(r.steps), r.time, r.wall_seconds,
                  r.end_reason.c_str(), r.final.unbalanced_ratio);
  }
  write_snapshot(run);
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  const std::int64_t rss_kb = col.sum(usage.ru_maxrss);
  nlohmann::json summary =
      make_summary(p.config, p.state, results, timers, col, wall_seconds, rss_kb, halo.stats());
  summary["templates"] = templates_json(p.templates);
  add_bond_summary(summary, p.state, col);
  if (!p.config.report.kind.empty()) {
    const nlohmann::json report = make_report(p.config, p.selections, run.selection_rows);
    summary["report"] = report;
    for (const auto& [key, value] : report.items())
      if (!value.is_array()) summary[key] = value;  // the stable top-level keys
    if (root) write_report_curve(out, report);
  }
  if (root) {
    io::write_json_atomically(out / "summary.json", summary);
    if (run.verbose) print_timer_table(summary);
  }
}

}  // namespace dem::cases
