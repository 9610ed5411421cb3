#include "cases/footing_report.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <numbers>

#include "cases/report_helpers.hpp"
#include "io/run_outputs.hpp"

namespace dem::cases {

using nlohmann::json;

namespace {

constexpr int kPose = 8;  // gid, x (3), q (4)

bool in_report(const io::ReportConfig& r, const Selection& sel) {
  return sel.name == r.soil ||
         std::find(r.geogrid_layers.begin(), r.geogrid_layers.end(), sel.name) != r.geogrid_layers.end();
}

// Pose rows by gid (rows sorted by gid).
const double* find_pose(const std::vector<double>& poses, core::Gid g) {
  std::size_t lo = 0, hi = poses.size() / kPose;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (static_cast<core::Gid>(poses[mid * kPose]) < g) lo = mid + 1;
    else hi = mid;
  }
  return lo < poses.size() / kPose && static_cast<core::Gid>(poses[lo * kPose]) == g ? &poses[lo * kPose] : nullptr;
}

core::Quat quat_of(const double* p) { return core::Quat(p[4], p[5], p[6], p[7]); }

// A maintained-load test (ASTM D1194; the paper's "small load increments"): every stage from the
// load stage on that holds the footing by a servo is one load, and its end point (the stage's
// last row) a point of the rate-free curve. The load is "settled" if the bed came to rest under
// it (the stage ended on stop_speed, stop_ratio or stop_wall_rest), "plunged" if the footing ran through its
// stop_wall_travel, else "creeping" (the stage reached its time or step bound still moving).
void add_held_loads(const io::CaseConfig& c, const ReportRowLayout& L, const std::vector<std::vector<double>>& rows,
                    const std::vector<std::string>& end_reasons, int w, double z0, json& j) {
  const io::ReportConfig& r = c.report;
  std::vector<double> target, pressure, settlement, rate;
  std::vector<std::string> state;
  std::vector<std::vector<const std::vector<double>*>> stage_rows(c.stages.size());  // in time order
  for (const std::vector<double>& row : rows) {
    const auto k = static_cast<std::size_t>(row[ReportRowLayout::kStage]);
    if (k < stage_rows.size()) stage_rows[k].push_back(&row);
  }
  for (std::size_t k = r.load_stage; k < end_reasons.size() && k < c.stages.size(); ++k) {
    const auto servo = c.stages[k].wall_servos.find(r.footing);
    if (servo == c.stages[k].wall_servos.end() || stage_rows[k].empty()) continue;
    const std::vector<double>& last = *stage_rows[k].back();
    target.push_back(servo->second.target_stress / 1e6);
    pressure.push_back(last[L.wall(w, ReportRowLayout::kNormalForce)] / r.footing_area / 1e6);
    settlement.push_back((z0 - wall_origin(L, last, w).z()) * 1e3);
    // The settlement rate as the hold ended, over its last rest window (0.1 s without one), or
    // over the whole stage if it was shorter: how far from rest a "creeping" load was. A load
    // that ran through its travel before its second row is measured from the last row of the
    // stage before it, where the load began.
    const double window = c.stages[k].rest_wall >= 0 ? c.stages[k].rest_time : 0.1;
    const double t_end = last[ReportRowLayout::kTime];
    const std::vector<double>* from = stage_rows[k].size() == 1 && k > 0 && !stage_rows[k - 1].empty()
                                          ? stage_rows[k - 1].back()
                                          : stage_rows[k].front();
    for (auto it = stage_rows[k].rbegin(); it != stage_rows[k].rend(); ++it)
      if ((**it)[ReportRowLayout::kTime] <= t_end - window) {
        from = *it;
        break;
      }
    const double span = t_end - (*from)[ReportRowLayout::kTime];
    rate.push_back(span > 0.0 ? (wall_origin(L, *from, w).z() - wall_origin(L, last, w).z()) / span * 1e3 : 0.0);
    const std::string& why = end_reasons[k];
    state.push_back(why == "stop_speed" || why == "stop_ratio" || why == "stop_wall_rest" ? "settled"
                    : why == "stop_wall_travel"                ? "plunged"
                                                               : "creeping");
  }
  if (target.empty()) return;
  j["held_target_MPa"] = target;
  j["held_pressure_MPa"] = pressure;
  j["held_settlement_mm"] = settlement;
  j["held_state"] = state;
  j["held_rate_mm_s"] = rate;
  // The bearing capacity lies between the last load held and the first the footing plunged
  // under (null: it plunged under none).
  double held = 0.0;
  json plunged = nullptr;
  for (std::size_t k = 0; k < target.size(); ++k) {
    if (state[k] == "plunged") {
      plunged = target[k];
      break;
    }
    held = target[k];
  }
  j["capacity_bracket_MPa"] = {held, plunged};
  // The largest load the bed came to rest under (null: none): with the next load, the bracket
  // of the rate-free capacity.
  json settled = nullptr;
  for (std::size_t k = 0; k < target.size(); ++k)
    if (state[k] == "settled") settled = target[k];
  j["max_settled_MPa"] = settled;
}

}  // namespace

std::vector<double> footing_poses(const io::CaseConfig& c, const std::vector<Selection>& selections,
                                  const core::State& s, core::Collectives& col) {
  std::vector<const Selection*> picked;
  for (const Selection& sel : selections)
    if (in_report(c.report, sel)) picked.push_back(&sel);
  std::vector<double> local;
  const core::BodyStore& bd = s.bodies;
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    if (std::none_of(picked.begin(), picked.end(), [&](const Selection* sel) { return sel->contains(bd.gid[b]); }))
      continue;
    const core::Quat& q = bd.q[b];
    local.insert(local.end(), {static_cast<double>(bd.gid[b]), bd.x[b].x(), bd.x[b].y(), bd.x[b].z(),
                               q.w(), q.x(), q.y(), q.z()});
  }
  std::vector<double> all = col.gather_all(local);
  std::vector<std::size_t> order(all.size() / kPose);
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[a * kPose] < all[b * kPose]; });
  std::vector<double> sorted;
  sorted.reserve(all.size());
  for (std::size_t k : order) sorted.insert(sorted.end(), all.begin() + k * kPose, all.begin() + (k + 1) * kPose);
  return sorted;
}

FootingEnd footing_end(const io::CaseConfig& c, const std::vector<Selection>& selections,
                       const core::State& s, core::Collectives& col) {
  FootingEnd end;
  end.poses = footing_poses(c, selections, s, col);
  const core::PebbleStore& pb = s.pebbles;
  const core::BondList& bl = s.bonds;
  for (const std::string& layer : c.report.geogrid_layers) {
    const Selection& sel = selections[selection_index(selections, layer)];
    double strain = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < bl.size() && bl.pebble1.size() == bl.size(); ++k) {
      const int i = bl.pebble1[k], j = bl.pebble2[k];
      if (bl.bonds[k].state != core::BondState::kBonded || static_cast<std::size_t>(pb.body[i]) >= s.bodies.n_owned)
        continue;
      if (!sel.contains(s.bodies.gid[pb.body[i]]) || !sel.contains(s.bodies.gid[pb.body[j]])) continue;
      // Axial strain Fn / (kn A (R1 + R2)): the bond's elongation over its length (eq 12a).
      strain = std::max(strain, bl.bonds[k].h.fn / (bl.section[k].kn_area * (pb.r[i] + pb.r[j])));
    }
    end.layer_strain.push_back(col.max(strain));
  }
  return end;
}

json footing_report(const io::CaseConfig& c, const ReportRowLayout& L, const core::State& s,
                    const std::vector<Selection>& selections,
                    const std::vector<std::vector<double>>& rows, const std::vector<double>& reference,
                    const FootingEnd& end) {
  const io::ReportConfig& r = c.report;
  const int w = wall_index(s, r.footing);
  json j;
  j["geogrid_layers"] = r.geogrid_layers.size();
  bool clumps = false;
  for (const io::StageConfig& st : c.stages) clumps |= !st.replace.template_name.empty();
  for (const io::BodyGroupConfig& g : c.bodies) clumps |= !g.clump.template_name.empty();
  j["particles"] = clumps ? "clumps" : "spheres";
  j["footing_area_m2"] = r.footing_area;
  // The curve: from the first row of the load stage with the footing touching (Fn > 0), the
  // pressure Fn / A and the settlement, the footing's descent since that row.
  std::vector<double> pressure, settlement;
  double z0 = std::nan("");
  for (std::size_t i = reference_row(rows, r.load_stage); i < rows.size(); ++i) {
    if (rows[i][ReportRowLayout::kStage] < r.load_stage) continue;
    const double fn = rows[i][L.wall(w, ReportRowLayout::kNormalForce)];
    const double z = wall_origin(L, rows[i], w).z();
    if (std::isnan(z0) && fn > 0.0) z0 = z;
    if (std::isnan(z0)) continue;
    pressure.push_back(fn / r.footing_area / 1e6);
    settlement.push_back((z0 - z) * 1e3);
  }
  j["pressure_MPa"] = pressure;
  j["settlement_mm"] = settlement;
  json at = json::object();
  for (double p : r.settlement_pressures) {
    std::string key = core::str(p / 1e6);
    at[key] = number_or_null(force_at(pressure, settlement, p / 1e6));
  }
  j["settlement_at_MPa"] = at;
  j["max_pressure_MPa"] = pressure.empty() ? 0.0 : *std::max_element(pressure.begin(), pressure.end());
  j["final_settlement_mm"] = settlement.empty() ? 0.0 : settlement.back();
  if (!std::isnan(z0)) add_held_loads(c, L, rows, end.stage_end_reasons, w, z0, j);
  // Against the state as the load stage began: geogrid layers and particle rotations.
  if (reference.empty()) return j;
  std::vector<json> max_disp, max_strain;
  for (std::size_t k = 0; k < r.geogrid_layers.size(); ++k) {
    const Selection& sel = selections[selection_index(selections, r.geogrid_layers[k])];
    double down = -std::numeric_limits<double>::infinity();
    for (core::Gid g : sel.gids) {
      const double* a = find_pose(reference, g);
      const double* b = find_pose(end.poses, g);
      if (a && b) down = std::max(down, a[3] - b[3]);
    }
    max_disp.push_back(number_or_null(down * 1e3));
    max_strain.push_back(number_or_null(end.layer_strain[k]));
  }
  j["geogrid_max_displacement_mm"] = max_disp;
  j["geogrid_max_strain"] = max_strain;
  // Rotation of each soil body since the reference: the angle of q_end q_ref^-1.
  std::array<std::int64_t, 3> classes{0, 0, 0};
  for (core::Gid g : selections[selection_index(selections, r.soil)].gids) {
    const double* a = find_pose(reference, g);
    const double* b = find_pose(end.poses, g);
    if (!a || !b) continue;
    const core::Quat rel = quat_of(b) * quat_of(a).conjugate();
    const double deg = 2.0 * std::acos(std::min(1.0, std::fabs(rel.w()))) * 180.0 / std::numbers::pi;
    ++classes[deg < 0.2 ? 0 : deg <= 1.0 ? 1 : 2];
  }
  const double n = static_cast<double>(classes[0] + classes[1] + classes[2]);
  j["rotation_class_fraction"] = n > 0 ? json{classes[0] / n, classes[1] / n, classes[2] / n} : json(nullptr);
  j["rotation_class_count"] = classes;
  j["rotation_class_limits_deg"] = {0.2, 1.0};
  return j;
}

void write_footing_curve(const std::filesystem::path& out, const json& report) {
  if (!report.contains("pressure_MPa")) return;
  io::write_text_atomically(out / "report_curve.csv", [&](std::ostream& f) {
    f << "pressure_MPa,settlement_mm\n";
    f.precision(10);
    for (std::size_t i = 0; i < report["pressure_MPa"].size(); ++i)
      f << report["pressure_MPa"][i].get<double>() << "," << report["settlement_mm"][i].get<double>() << "\n";
  });
}

}  // namespace dem::cases
