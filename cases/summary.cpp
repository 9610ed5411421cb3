#include "cases/summary.hpp"

#include <cstdio>

#include "dem_version.hpp"

namespace dem::cases {

using nlohmann::json;

namespace {
json vec(const core::Vec3& v) { return json::array({v[0], v[1], v[2]}); }

json measures_json(const core::Measures& m) {
  return {{"bodies", m.bodies},
          {"contacts", m.contacts},
          {"wall_contacts", m.wall_contacts},
          {"candidate_pairs", m.candidate_pairs},
          {"kinetic_energy", m.kinetic_energy},
          {"unbalanced_ratio", std::isfinite(m.unbalanced_ratio) ? json(m.unbalanced_ratio) : json(nullptr)},
          {"mean_contact_force", m.mean_contact_force},
          {"max_contact_force", m.max_contact_force},
          {"coordination", m.coordination},
          {"max_speed", m.max_speed},
          {"rms_speed", std::isfinite(m.rms_speed) ? json(m.rms_speed) : json(nullptr)},  // null: not recorded
          {"imbalance", m.imbalance}};
}
}  // namespace

json resolved_parameters(const io::CaseConfig& c, const core::State& s, std::int64_t bodies) {
  json materials = json::array();
  for (const core::Material& m : c.materials)
    materials.push_back({{"name", m.name}, {"wall", m.is_wall}, {"density", m.density}, {"mass_scale", m.mass_scale},
                         {"emod", m.emod}, {"kratio", m.kratio}, {"friction", m.friction},
                         {"damp_normal", m.damp_normal}, {"damp_shear", m.damp_shear},
                         {"dashpot_mode", m.dashpot_mode},
                         {"normal_force", m.normal_mode == core::NormalForceMode::kAbsolute ? "absolute" : "incremental"},
                         {"local_damping", m.local_damping}});
  return {{"case", c.name},
          {"config", c.file},
          {"bodies", bodies},
          {"walls", s.walls.size()},
          {"dt_mode", c.dt_auto ? "auto" : "fixed"},
          {"dt", s.dt},
          {"dt_critical_estimate", s.dt_critical},
          {"dt_safety", c.dt_safety},
          {"skin", c.skin},
          {"sphere_orientation", c.sphere_orientation},
          {"gravity", vec(c.gravity)},
          {"integrator", "leapfrog (PFC central difference), half-step velocities"},
          {"materials", materials}};
}

json make_summary(const io::CaseConfig& c, const core::State& s,
                  const std::vector<StageResult>& stages, const core::StageTimers& timers,
                  core::Collectives& col, double wall_seconds, std::int64_t peak_rss_kb,
                  const core::HaloStats& halo) {
  json j;
  j["case"] = c.name;
  j["code_version"] = DEM_CODE_VERSION;
  j["ranks"] = col.size();
  j["steps"] = s.step;
  j["time"] = s.time;
  j["wall_seconds"] = col.max(wall_seconds);
  j["peak_rss_kb"] = peak_rss_kb;
  j["rebuilds"] = s.rebuilds;
  j["state_hash"] = core::state_hash(s, col);
  j["parameters"] = resolved_parameters(c, s, col.sum(static_cast<std::int64_t>(s.bodies.n_owned)));
  json st = json::array();
  std::int64_t timed_steps = 0;
  double timed_seconds = 0.0;
  for (const StageResult& r : stages) {
    st.push_back({{"name", r.name}, {"steps", r.steps}, {"time", r.time},
                  {"wall_seconds", col.max(r.wall_seconds)}, {"end_reason", r.end_reason},
                  {"final", measures_json(r.final)}});
    for (const io::StageConfig& sc : c.stages)
      if (sc.name == r.name && sc.timed) timed_steps += r.steps, timed_seconds += col.max(r.wall_seconds);
  }
  j["stages"] = st;
  // Stages a run-ending stage (end_run_on) left out.
  json not_run = json::array();
  for (std::size_t k = stages.size(); k < c.stages.size(); ++k) not_run.push_back(c.stages[k].name);
  j["stages_not_run"] = not_run;
  if (timed_steps > 0) {
    j["timed_steps"] = timed_steps;
    j["timed_seconds"] = timed_seconds;
    j["bodies_steps_per_second"] = static_cast<double>(timed_steps) *
                                   j["parameters"]["bodies"].get<double>() / timed_seconds;
  }
  j["final"] = stages.empty() ? json(nullptr) : measures_json(stages.back().final);
  if (!stages.empty() && stages.back().final.bodies > 0) {  // the peers' benchmark figures
    const core::Measures& f = stages.back().final;
    j["contacts_per_particle"] = 2.0 * static_cast<double>(f.contacts) / f.bodies;
    j["neigh_pairs_per_particle"] = static_cast<double>(f.candidate_pairs) / f.bodies;
    const double pebbles = static_cast<double>(col.sum(static_cast<std::int64_t>(s.pebbles.n_owned)));
    j["pebbles"] = pebbles;
    j["contacts_per_pebble"] = 2.0 * static_cast<double>(f.contacts) / pebbles;
  }
  j["neigh_builds"] = s.rebuilds;
  json walls = json::array();
  for (const core::Wall& w : s.walls)
    walls.push_back({{"name", w.name}, {"force", vec(w.force)}, {"torque", vec(w.torque)},
                     {"normal_force", w.normal_force}, {"origin", vec(w.origin)},
                     {"radius", w.radius}});
  j["walls"] = walls;
  j["timers"] = timer_table(timers, col);
  // Over this job, all ranks: the timers over these measure each item's cost (bench/balance).
  const core::WorkItems& items = s.work_items;
  j["work_items"] = {{"body_steps", col.sum(items.body_steps)},
                     {"pebble_steps", col.sum(items.pebble_steps)},
                     {"pair_steps", col.sum(items.pair_steps)},
                     {"bond_steps", col.sum(items.bond_steps)}};
  j["halo"] = {{"bytes_sent", col.sum(halo.bytes_sent)},
               {"messages_sent", col.sum(halo.messages_sent)},
               {"balance", c.decomposition.balance},
               {"rebalances", halo.rebalances},
               {"last_imbalance_before", halo.last_imbalance_before},
               {"last_imbalance_after", halo.last_imbalance_after},
               {"time_rebalances", halo.time_rebalances},
               {"last_work_imbalance", halo.last_work_imbalance},
               {"share_min", col.min(halo.share)},
               {"share_max", col.max(halo.share)},
               {"ghosts_max", col.max(double(halo.ghosts))},
               {"ghosts_mean", double(col.sum(halo.ghosts)) / col.size()},
               {"owned_max", col.max(double(s.bodies.n_owned))},
               {"neighbours_max", col.max(double(halo.neighbours))},
               {"neighbours_mean", double(col.sum(halo.neighbours)) / col.size()},
               {"blocks", halo.blocks},
               {"edge_cut", halo.edge_cut}};
  return j;
}

json templates_json(const std::vector<TemplateReport>& templates) {
  json out = json::array();
  for (const TemplateReport& r : templates) {
    json j = {{"name", r.name}, {"source", r.source}, {"mass_from", r.mass_from},
              {"pebbles", r.pebbles}, {"mass_volume", r.mass_volume},
              {"union_volume", r.union_volume}, {"principal_inertia", vec(r.principal_inertia)},
              {"bounding_radius", r.bounding_radius}};
    if (r.mesh_volume > 0.0) {
      j["mesh_volume"] = r.mesh_volume;
      j["union_over_mesh_volume"] = r.union_volume / r.mesh_volume;
      j["max_surface_deviation"] = r.max_surface_deviation;
      j["max_surface_deviation_relative"] = r.max_surface_deviation_relative;
    }
    out.push_back(j);
  }
  return out;
}

json timer_table(const core::StageTimers& timers, core::Collectives& col) {
  json table = json::object();
  for (int k = 0; k < static_cast<int>(core::Stage::kCount); ++k) {
    const double t = timers.seconds[k];
    const double sum_t = static_cast<double>(col.sum(static_cast<std::int64_t>(t * 1e9))) * 1e-9;
    table[std::string(core::stage_name(static_cast<core::Stage>(k)))] = {
        {"min", col.min(t)}, {"avg", sum_t / col.size()}, {"max", col.max(t)}};
  }
  return table;
}

void print_timers(const json& table) {
  std::printf("%-14s %10s %10s %10s\n", "stage", "min s", "avg s", "max s");
  for (const auto& [name, t] : table.items())
    std::printf("%-14s %10.3f %10.3f %10.3f\n", name.c_str(), t["min"].get<double>(),
                t["avg"].get<double>(), t["max"].get<double>());
}

void print_timer_table(const json& summary) {
  print_timers(summary["timers"]);
  std::printf("state_hash %s  steps %lld  wall %.2f s\n",
              summary["state_hash"].get<std::string>().c_str(),
              static_cast<long long>(summary["steps"].get<std::int64_t>()),
              summary["wall_seconds"].get<double>());
}

}  // namespace dem::cases
