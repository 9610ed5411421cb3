// The footing report (docs/CONFIG.md [report] kind = "footing"; paper section 4, Figs 14-17):
// the load-settlement curve of the footing wall, the settlement at given pressures, and, against
// the state as the load stage began, the largest downward displacement of each geogrid layer, the
// largest tensile bond strain in it, and the classes of soil particle rotation (< 0.2°, 0.2-1°,
// > 1°, Fig 15). A maintained-load test (the footing held by a servo in the load stage and the
// stages after it, one load each) also gives each load's end point and the bracket of loads in
// which the bed stopped holding.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cases/case_builder.hpp"
#include "cases/report_rows.hpp"
#include "core/interfaces.hpp"

namespace dem::cases {

// Poses of the report's bodies (its soil and geogrid selections), 8 values per body (gid, x, y,
// z, qw, qx, qy, qz) in gid order, on every rank (a collective).
std::vector<double> footing_poses(const io::CaseConfig& config, const std::vector<Selection>& selections,
                                  const core::State& state, core::Collectives& collectives);

// What the report needs of the final state (collectives; every rank gets the same).
struct FootingEnd {
  std::vector<double> poses;        // footing_poses at the end
  std::vector<double> layer_strain; // per geogrid layer: largest axial strain of its intact bonds
  std::vector<std::string> stage_end_reasons;  // of the stages run, in order (held loads)
};
FootingEnd footing_end(const io::CaseConfig& config, const std::vector<Selection>& selections,
                       const core::State& state, core::Collectives& collectives);

// reference: footing_poses as the load stage began (empty if it never did).
nlohmann::json footing_report(const io::CaseConfig& config, const ReportRowLayout& layout,
                              const core::State& state, const std::vector<Selection>& selections,
                              const std::vector<std::vector<double>>& rows,
                              const std::vector<double>& reference, const FootingEnd& end);
// report_curve.csv of a footing: pressure_MPa, settlement_mm.
void write_footing_curve(const std::filesystem::path& out, const nlohmann::json& report);

}  // namespace dem::cases
