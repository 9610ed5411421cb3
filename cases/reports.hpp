// End-of-run reports computed from the selection series (summary.json keys are stable):
//  - tensile (geogrid index test, ASTM D6637 style): strain = change of the clamp separation over
//    its initial value (the gauge length), tensile force = mean of the two clamp reactions along
//    the axis, per unit specimen width. Keys: direction, strength_kN_per_m (peak),
//    force_at_2pct_kN_per_m, force_at_5pct_kN_per_m (interpolated on the curve; null if the test
//    did not reach that strain), secant stiffness J2 and J5 (kN/m), gauge_length_mm, and the curve.
//  - cantilever: tip_deflection_mm = fall of the tip selection's mean centre (initial - final z).
//  - triaxial: stress-strain of a cylindrical specimen between two platens (paper Fig 4):
//    elastic_modulus_MPa (slope of the unloading branch), confining_stress_kPa, and the curve.
// Bonds: intact and broken counts and break modes (each bond counted once, by the rank owning
// the body of its first pebble).
#pragma once
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "cases/case_builder.hpp"
#include "cases/footing_report.hpp"
#include "core/interfaces.hpp"

namespace dem::cases {

// rows: the reports' series (cases/report_rows.hpp) of this state's selections and walls.
nlohmann::json make_report(const io::CaseConfig& config, const std::vector<Selection>& selections,
                           const core::State& state, const std::vector<std::vector<double>>& rows,
                           const std::vector<nlohmann::json>& fabric_events = {},
                           const std::vector<double>& footing_reference = {},
                           const FootingEnd* footing_end = nullptr);
// report_curve.csv: tensile (strain, force_kN_per_m), triaxial (time, stage, strains, stresses,
// porosity); nothing for other kinds.
void write_report_curve(const std::filesystem::path& out, const nlohmann::json& report);
void add_bond_summary(nlohmann::json& summary, const core::State& state, core::Collectives& col);

}  // namespace dem::cases
