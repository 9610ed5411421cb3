// The reports' time series: one row per series row (and one at the end of every stage), kept in
// memory and in checkpoints, from which the end-of-run reports (cases/reports.hpp) are computed.
// Row layout: time, stage index, solid volume (sum of body mass / material density, m^3), then per
// selection its resultant force (3) and mean centre (3), then per wall its reaction force (3),
// normal force, reference point (3) and radius (cylinders; 0 otherwise).
#pragma once
#include <cstddef>
#include <vector>

#include "cases/case_builder.hpp"
#include "cases/selections.hpp"
#include "core/interfaces.hpp"

namespace dem::cases {

struct ReportRowLayout {
  int selections = 0;
  int walls = 0;
  static constexpr int kTime = 0, kStage = 1, kSolidVolume = 2, kHeader = 3;
  enum SelectionValue { kForce = 0, kCentre = 3 };                          // + axis
  enum WallValue { kWallForce = 0, kNormalForce = 3, kOrigin = 4, kRadius = 7 };  // + axis
  int width() const { return kHeader + 6 * selections + 8 * walls; }
  int selection(int k, int value) const { return kHeader + 6 * k + value; }
  int wall(int w, int value) const { return kHeader + 6 * selections + 8 * w + value; }
};

ReportRowLayout report_row_layout(const core::State& state, const std::vector<Selection>& selections);
// A collective (exact reductions): every rank gets the same row. The wall reactions must be
// reduced already (core::reduce_wall_reactions); measures: the selections' (measure_selections),
// when the caller has them this step, else they are measured here.
std::vector<double> report_row(const core::State& state, const std::vector<Selection>& selections,
                               int stage, core::Collectives& collectives,
                               const std::vector<SelectionMeasure>* measures = nullptr);

}  // namespace dem::cases
