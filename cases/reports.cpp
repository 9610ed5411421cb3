#include "cases/reports.hpp"

#include <cmath>
#include <numbers>

#include "cases/curve_window.hpp"
#include "cases/footing_report.hpp"
#include "cases/report_helpers.hpp"
#include "cases/report_rows.hpp"
#include "io/run_outputs.hpp"

namespace dem::cases {

using nlohmann::json;

namespace {

// Least-squares slope of y on x over [first, last); NaN for fewer than 2 distinct points.
double slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
             std::size_t last) {
  const double n = static_cast<double>(last - first);
  double mx = 0.0, my = 0.0;
  for (std::size_t i = first; i < last; ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = first; i < last; ++i)
    sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  return last - first >= 2 && sxx > 0.0 ? sxy / sxx : std::nan("");
}

json tensile_report(const io::ReportConfig& r, const ReportRowLayout& L,
                    const std::vector<Selection>& selections,
                    const std::vector<std::vector<double>>& rows) {
  const int lo = selection_index(selections, r.clamp_lo), hi = selection_index(selections, r.clamp_hi);
  auto centre = [&](const std::vector<double>& row, int k) {
    return row[L.selection(k, ReportRowLayout::kCentre + r.axis)];
  };
  auto force = [&](const std::vector<double>& row, int k) {
    return row[L.selection(k, ReportRowLayout::kForce + r.axis)];
  };
  const double gauge = centre(rows[0], hi) - centre(rows[0], lo);
  std::vector<double> strain, tension;
  for (const auto& row : rows) {
    strain.push_back((centre(row, hi) - centre(row, lo) - gauge) / gauge);
    // The specimen pulls the low clamp towards +axis and the high one towards -axis.
    tension.push_back(0.5 * (force(row, lo) - force(row, hi)) / r.width * 1e-3);  // kN/m
  }
  double peak = 0.0, peak_strain = 0.0;
  for (std::size_t i = 0; i < tension.size(); ++i)
    if (tension[i] > peak) peak = tension[i], peak_strain = strain[i];
  const double f2 = force_at(strain, tension, 0.02), f5 = force_at(strain, tension, 0.05);
  json j;
  j["direction"] = r.direction;
  j["gauge_length_mm"] = gauge * 1e3;
  j["width_mm"] = r.width * 1e3;
  j["strength_kN_per_m"] = peak;
  j["strain_at_strength"] = peak_strain;
  j["force_at_2pct_kN_per_m"] = number_or_null(f2);
  j["force_at_5pct_kN_per_m"] = number_or_null(f5);
  j["secant_stiffness_2pct_kN_per_m"] = number_or_null(f2 / 0.02);
  j["secant_stiffness_5pct_kN_per_m"] = number_or_null(f5 / 0.05);
  j["max_strain"] = strain.back();
  j["curve_strain"] = strain;
  j["curve_force_kN_per_m"] = tension;
  return j;
}

json cantilever_report(const io::ReportConfig& r, const ReportRowLayout& L,
                       const std::vector<Selection>& selections,
                       const std::vector<std::vector<double>>& rows) {
  const int tip = selection_index(selections, r.tip);
  const int z = L.selection(tip, ReportRowLayout::kCentre + 2);
  json j;
  j["tip_deflection_mm"] = (rows.front()[z] - rows.back()[z]) * 1e3;
  j["tip_fall_curve_time"] = json::array();
  j["tip_fall_curve_mm"] = json::array();
  for (const auto& row : rows) {
    j["tip_fall_curve_time"].push_back(row[ReportRowLayout::kTime]);
    j["tip_fall_curve_mm"].push_back((rows.front()[z] - row[z]) * 1e3);
  }
  return j;
}

// Triaxial test (paper section 2.1, Fig 4): stresses on the platens and the confining cylinder,
// strains from the platen distance H and the cylinder radius R relative to the start of loading
// (the last row before the load stage), compression positive:
//   sigma_a = (Fn_top + Fn_bottom) / 2 / (pi R^2),  sigma_r = Fn_cyl / (2 pi R H),  q = sigma_a - sigma_r
//   eps_a = (H0 - H) / H0,  eps_r = (R0 - R) / R0,  eps_v = 1 - (R^2 H) / (R0^2 H0)
// The elastic modulus is the least-squares slope dq/d eps_a of the unloading branch (the load
// stage's last row and the unload stage's rows), Poisson's ratio -d eps_r / d eps_a there.
json triaxial_report(const io::ReportConfig& r, const ReportRowLayout& L, const core::State& s,
                     const std::vector<std::vector<double>>& rows) {
  const int top = wall_index(s, r.top), bottom = wall_index(s, r.bottom);
  const int cyl = wall_index(s, r.cylinder);
  const core::Vec3 axis = s.walls[cyl].normal;
  const std::size_t first = reference_row(rows, r.load_stage);
  json j;
  j["load_stage"] = r.load_stage;  // stage indices, as curve_stage
  j["unload_stage"] = r.unload_stage;
  j["reload_stage"] = r.reload_stage >= 0 ? json(r.reload_stage) : json(nullptr);
  if (first == rows.size()) return j;  // loading never began
  std::vector<double> ea, er, ev, sa, sr, q, porosity, time;
  std::vector<int> stage;
  double h0 = 0.0, r0 = 0.0;
  for (std::size_t i = first; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const double h = std::abs((wall_origin(L, row, top) - wall_origin(L, row, bottom)).dot(axis));
    const double radius = row[L.wall(cyl, ReportRowLayout::kRadius)];
    if (i == first) h0 = h, r0 = radius;
    const double area = std::numbers::pi * radius * radius;
    sa.push_back(0.5 * (row[L.wall(top, ReportRowLayout::kNormalForce)] +
                        row[L.wall(bottom, ReportRowLayout::kNormalForce)]) / area);
    sr.push_back(row[L.wall(cyl, ReportRowLayout::kNormalForce)] /
                 (2.0 * std::numbers::pi * radius * h));
    q.push_back(sa.back() - sr.back());
    ea.push_back((h0 - h) / h0);
    er.push_back((r0 - radius) / r0);
    ev.push_back(1.0 - (radius * radius * h) / (r0 * r0 * h0));
    porosity.push_back(1.0 - row[ReportRowLayout::kSolidVolume] / (area * h));
    time.push_back(row[ReportRowLayout::kTime]);
    // The reference row belongs to loading: strain 0 there.
    stage.push_back(i == first ? r.load_stage : static_cast<int>(row[ReportRowLayout::kStage]));
  }
  // Rows of a stage, and the branch that starts at the previous stage's last row.
  auto branch = [&](int st, std::size_t& b, std::size_t& e) {
    b = e = 0;
    for (std::size_t i = 0; i < stage.size(); ++i)
      if (stage[i] == st) {
        if (e == 0) b = i == 0 ? 0 : i - 1;
        e = i + 1;
      }
    return e > b + 1;
  };
  std::size_t lb, le, ub, ue, rb, re;
  const bool loaded = branch(r.load_stage, lb, le);
  const bool unloaded = branch(r.unload_stage, ub, ue);
  const bool reloaded = r.reload_stage >= 0 && branch(r.reload_stage, rb, re);
  const double e_unload = unloaded ? slope(ea, q, ub, ue) : std::nan("");
  double peak_q = 0.0, max_ea = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) peak_q = std::max(peak_q, q[i]), max_ea = std::max(max_ea, ea[i]);
  double mean_sr = 0.0;
  const std::size_t n_conf = unloaded ? ue : le;
  for (std::size_t i = 0; i < n_conf; ++i) mean_sr += sr[i] / static_cast<double>(n_conf);
  j["elastic_modulus_MPa"] = number_or_null(e_unload * 1e-6);
  j["confining_stress_kPa"] = mean_sr * 1e-3;
  j["elastic_modulus_reload_MPa"] =
      number_or_null(reloaded ? slope(ea, q, rb, re) * 1e-6 : std::nan(""));
  j["loading_secant_modulus_MPa"] =
      number_or_null(loaded && ea[le - 1] > 0.0 ? (q[le - 1] - q[0]) / ea[le - 1] * 1e-6 : std::nan(""));
  j["poisson_ratio_unload"] = number_or_null(unloaded ? -slope(ea, er, ub, ue) : std::nan(""));
  j["unload_points"] = unloaded ? ue - ub : 0;
  j["axial_stress_at_start_kPa"] = sa[0] * 1e-3;
  j["radial_stress_at_start_kPa"] = sr[0] * 1e-3;
  j["peak_deviator_kPa"] = peak_q * 1e-3;
  j["max_axial_strain"] = max_ea;
  j["porosity_at_start"] = porosity[0];
  j["height_at_start_mm"] = h0 * 1e3;
  j["diameter_at_start_mm"] = 2.0 * r0 * 1e3;
  auto to_kpa = [](std::vector<double> v) { for (double& x : v) x *= 1e-3; return v; };
  j["curve_time"] = time;
  j["curve_stage"] = stage;
  j["curve_axial_strain"] = ea;
  j["curve_radial_strain"] = er;
  j["curve_volumetric_strain"] = ev;
  j["curve_axial_stress_kPa"] = to_kpa(sa);
  j["curve_radial_stress_kPa"] = to_kpa(sr);
  j["curve_deviator_kPa"] = to_kpa(q);
  j["curve_porosity"] = porosity;
  return j;
}

// Direct shear (paper section 2.2, eqs 5-6, Figs 6-7): per box, the slide d of the lower half
// from the start of the shear stage, the sliding area A = L (B - d), sigma_n = Fn_platen / A and
// tau = F_S / A with F_S = (Fx_upper - Fx_lower) / 2, the mean of the two halves' reactions along
// the slide. Peak: the largest tau; smoothed peak: the largest mean tau over a peak_window of
// slide (cases/curve_window.hpp); residual: the mean tau from residual_from of slide on.
// Mohr-Coulomb: phi = atan of the least-squares slope through the origin of tau against sigma_n
// (cohesionless), and a fit tau = c + sigma tan(phi) with a cohesion intercept; sigma_n is the
// measured one (eq 5) at the peak, and its mean over the residual window, so a lag of the servo
// as the specimen dilates does not bias the angles.
json direct_shear_report(const io::CaseConfig& c, const ReportRowLayout& L, const core::State& s,
                         const std::vector<std::vector<double>>& rows,
                         const std::vector<json>& fabric_events) {
  const io::ReportConfig& r = c.report;
  const io::StageConfig& shear = c.stages[r.shear_stage];
  const std::size_t first = reference_row(rows, r.shear_stage);
  json j;
  j["shear_stage"] = r.shear_stage;
  if (first == rows.size()) return j;
  std::vector<double> sigma_target, sigma_peak, sigma_res, peaks, residuals, peaks_smoothed, sigma_peak_smoothed;
  json boxes = json::array();
  for (const io::ReportConfig::ShearBox& box : r.boxes) {
    const int lo = wall_index(s, box.lower), up = wall_index(s, box.upper), pl = wall_index(s, box.platen);
    const core::Vec3 dir = shear.wall_velocities.at(box.lower).normalized();
    auto at = [&](const std::vector<double>& row, int w, int v) { return row[L.wall(w, v)]; };
    const core::Vec3 start = wall_origin(L, rows[first], lo);
    std::vector<double> slide, sigma, tau, time;
    for (std::size_t i = first; i < rows.size(); ++i) {
      const auto& row = rows[i];
      const double d = (wall_origin(L, row, lo) - start).dot(dir);
      const double area = r.length * (r.width_along - d);
      core::Vec3 f_lo, f_up;
      for (int k = 0; k < 3; ++k)
        f_lo[k] = at(row, lo, ReportRowLayout::kWallForce + k), f_up[k] = at(row, up, ReportRowLayout::kWallForce + k);
      slide.push_back(d * 1e3);
      sigma.push_back(at(row, pl, ReportRowLayout::kNormalForce) / area * 1e-3);
      tau.push_back(0.5 * (f_up - f_lo).dot(dir) / area * 1e-3);
      time.push_back(row[ReportRowLayout::kTime]);
    }
    std::size_t ipeak = 0;
    for (std::size_t i = 0; i < tau.size(); ++i)
      if (tau[i] > tau[ipeak]) ipeak = i;
    double res = 0.0, sig_res = 0.0, sig_mean = 0.0;
    int n_res = 0;
    for (std::size_t i = 0; i < tau.size(); ++i) {
      sig_mean += sigma[i] / static_cast<double>(tau.size());
      if (slide[i] >= r.residual_from * 1e3) res += tau[i], sig_res += sigma[i], ++n_res;
    }
    const WindowPeak smooth = windowed_peak(slide, tau, r.peak_window * 1e3);
    const double target = shear.wall_servos.at(box.platen).target_stress * 1e-3;
    sigma_target.push_back(target);
    peaks.push_back(tau[ipeak]);
    sigma_peak.push_back(sigma[ipeak]);
    peaks_smoothed.push_back(smooth.mean);
    sigma_peak_smoothed.push_back(window_mean(sigma, smooth));
    residuals.push_back(n_res > 0 ? res / n_res : std::nan(""));
    sigma_res.push_back(n_res > 0 ? sig_res / n_res : std::nan(""));
    boxes.push_back({{"lower", box.lower}, {"normal_stress_kPa", target},
                     {"mean_measured_normal_stress_kPa", sig_mean},
                     {"peak_shear_stress_kPa", tau[ipeak]}, {"slide_at_peak_mm", slide[ipeak]},
                     {"normal_stress_at_peak_kPa", sigma[ipeak]},
                     {"peak_smoothed_shear_stress_kPa", number_or_null(smooth.mean)},
                     {"slide_at_peak_smoothed_mm", number_or_null(window_mean(slide, smooth))},
                     {"normal_stress_at_peak_smoothed_kPa", number_or_null(sigma_peak_smoothed.back())},
                     {"residual_normal_stress_kPa", number_or_null(sigma_res.back())},
                     {"residual_shear_stress_kPa", number_or_null(residuals.back())},
                     {"residual_points", n_res}, {"max_slide_mm", slide.back()},
                     {"curve_time", time}, {"curve_slide_mm", slide},
                     {"curve_normal_stress_kPa", sigma}, {"curve_shear_stress_kPa", tau}});
  }
  // Mohr-Coulomb fits over the boxes.
  auto fit = [&](const std::vector<double>& sig, const std::vector<double>& t, json& out,
                 const std::string& name) {
    double sxx = 0.0, sxy = 0.0, mx = 0.0, my = 0.0;
    const double n = static_cast<double>(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
      sxx += sig[k] * sig[k], sxy += sig[k] * t[k];
      mx += sig[k] / n, my += t[k] / n;
    }
    out["phi_" + name + "_deg"] = number_or_null(std::atan(sxy / sxx) * 180.0 / std::numbers::pi);
    double cxx = 0.0, cxy = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k)
      cxx += (sig[k] - mx) * (sig[k] - mx), cxy += (sig[k] - mx) * (t[k] - my);
    const double slope = t.size() >= 2 && cxx > 0.0 ? cxy / cxx : std::nan("");
    out["phi_" + name + "_fit_deg"] = number_or_null(std::atan(slope) * 180.0 / std::numbers::pi);
    out["cohesion_" + name + "_kPa"] = number_or_null(my - slope * mx);
  };
  j["normal_stress_kPa"] = sigma_target;
  j["peak_shear_stress_kPa"] = peaks;
  j["residual_shear_stress_kPa"] = json::array();
  for (double v : residuals) j["residual_shear_stress_kPa"].push_back(number_or_null(v));
  j["normal_stress_at_peak_kPa"] = sigma_peak;
  j["residual_normal_stress_kPa"] = json::array();
  for (double v : sigma_res) j["residual_normal_stress_kPa"].push_back(number_or_null(v));
  fit(sigma_peak, peaks, j, "peak");
  j["peak_window_mm"] = r.peak_window * 1e3;
  j["peak_smoothed_shear_stress_kPa"] = json::array();
  j["normal_stress_at_peak_smoothed_kPa"] = json::array();
  for (std::size_t k = 0; k < peaks_smoothed.size(); ++k) {
    j["peak_smoothed_shear_stress_kPa"].push_back(number_or_null(peaks_smoothed[k]));
    j["normal_stress_at_peak_smoothed_kPa"].push_back(number_or_null(sigma_peak_smoothed[k]));
  }
  fit(sigma_peak_smoothed, peaks_smoothed, j, "peak_smoothed");
  fit(sigma_res, residuals, j, "residual");
  j["shear_velocity_m_per_s"] = shear.wall_velocities.at(r.boxes.front().lower).norm();
  j["fabric"] = fabric_events;
  j["boxes"] = boxes;
  return j;
}

// Writes one CSV of the named curve_* arrays (equal lengths), atomically.
void write_curve_csv(const std::filesystem::path& out, const json& report,
                     const std::vector<std::string>& columns) {
  io::write_text_atomically(out / "report_curve.csv", [&](std::ostream& f) {
    f.precision(10);
    for (std::size_t c = 0; c < columns.size(); ++c) f << (c ? "," : "") << columns[c];
    f << "\n";
    const std::size_t n = report["curve_" + columns[0]].size();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < columns.size(); ++c)
        f << (c ? "," : "") << report["curve_" + columns[c]][i].get<double>();
      f << "\n";
    }
  });
}

}  // namespace

json make_report(const io::CaseConfig& c, const std::vector<Selection>& selections,
                 const core::State& state, const std::vector<std::vector<double>>& rows,
                 const std::vector<json>& fabric_events, const std::vector<double>& footing_reference,
                 const FootingEnd* footing_end) {
  const io::ReportConfig& r = c.report;
  const ReportRowLayout layout = report_row_layout(state, selections);
  json j;
  j["kind"] = r.kind;
  if (rows.empty()) return j;
  if (r.kind == "tensile") j.update(tensile_report(r, layout, selections, rows));
  else if (r.kind == "cantilever") j.update(cantilever_report(r, layout, selections, rows));
  else if (r.kind == "triaxial") j.update(triaxial_report(r, layout, state, rows));
  else if (r.kind == "direct_shear") j.update(direct_shear_report(c, layout, state, rows, fabric_events));
  else if (r.kind == "footing" && footing_end)
    j.update(footing_report(c, layout, state, selections, rows, footing_reference, *footing_end));
  return j;
}

void write_report_curve(const std::filesystem::path& out, const json& report) {
  const std::string kind = report.value("kind", "");
  if (kind == "tensile" && report.contains("curve_strain"))
    write_curve_csv(out, report, {"strain", "force_kN_per_m"});
  else if (kind == "triaxial" && report.contains("curve_axial_strain"))
    write_curve_csv(out, report, {"time", "stage", "axial_strain", "radial_strain",
                                  "volumetric_strain", "axial_stress_kPa", "radial_stress_kPa",
                                  "deviator_kPa", "porosity"});
  else if (kind == "footing")
    write_footing_curve(out, report);
}
void add_bond_summary(json& summary, const core::State& s, core::Collectives& col) {
  std::int64_t intact = 0, tension = 0, shear = 0;
  const core::BondList& bl = s.bonds;
  for (std::size_t k = 0; k < bl.size(); ++k) {
    if (!core::of_owned_body(s.pebbles, bl.pebble1[k], s.bodies.n_owned))
      continue;  // counted by the rank owning the first pebble's body
    switch (bl.bonds[k].state) {
      case core::BondState::kBonded: ++intact; break;
      case core::BondState::kBrokenTension: ++tension; break;
      case core::BondState::kBrokenShear: ++shear; break;
    }
  }
  intact = col.sum(intact), tension = col.sum(tension), shear = col.sum(shear);
  if (intact + tension + shear == 0) return;
  summary["bonds"] = {{"intact", intact}, {"broken_tension", tension}, {"broken_shear", shear},
                      {"models", s.bond_models.size()}};
}

}  // namespace dem::cases
