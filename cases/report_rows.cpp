#include "cases/report_rows.hpp"

#include "cases/selections.hpp"
#include "core/exact_sum.hpp"

namespace dem::cases {

ReportRowLayout report_row_layout(const core::State& s, const std::vector<Selection>& selections) {
  return {static_cast<int>(selections.size()), static_cast<int>(s.walls.size())};
}

std::vector<double> report_row(const core::State& s, const std::vector<Selection>& selections,
                               int stage, core::Collectives& col,
                               const std::vector<SelectionMeasure>* measures) {
  const ReportRowLayout layout = report_row_layout(s, selections);
  std::vector<double> row(layout.width(), 0.0);
  row[ReportRowLayout::kTime] = s.time;
  row[ReportRowLayout::kStage] = stage;
  core::ExactSum volume;
  for (std::size_t b = 0; b < s.bodies.n_owned; ++b)
    volume.add(s.bodies.mass[b] / s.materials[s.bodies.material[b]].inertial_density());
  col.sum_exact(std::span<core::ExactSum>(&volume, 1));
  row[ReportRowLayout::kSolidVolume] = volume.value();
  const std::vector<SelectionMeasure> sm =
      measures ? *measures : measure_selections(s, selections, col);
  for (int k = 0; k < layout.selections; ++k)
    for (int c = 0; c < 3; ++c) {
      row[layout.selection(k, ReportRowLayout::kForce + c)] = sm[k].force[c];
      row[layout.selection(k, ReportRowLayout::kCentre + c)] = sm[k].mean_x[c];
    }
  for (int w = 0; w < layout.walls; ++w) {
    const core::Wall& wall = s.walls[w];
    for (int c = 0; c < 3; ++c) {
      row[layout.wall(w, ReportRowLayout::kWallForce + c)] = wall.force[c];
      row[layout.wall(w, ReportRowLayout::kOrigin + c)] = wall.origin[c];
    }
    row[layout.wall(w, ReportRowLayout::kNormalForce)] = wall.normal_force;
    row[layout.wall(w, ReportRowLayout::kRadius)] =
        wall.kind == core::WallKind::kCylinder ? wall.radius : 0.0;
  }
  return row;
}

}  // namespace dem::cases
