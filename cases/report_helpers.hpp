// Small helpers the end-of-run reports share (cases/reports.cpp, cases/footing_report.cpp).
#pragma once
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "cases/case_builder.hpp"
#include "cases/report_rows.hpp"

namespace dem::cases {

inline int selection_index(const std::vector<Selection>& selections, const std::string& name) {
  for (std::size_t k = 0; k < selections.size(); ++k)
    if (selections[k].name == name) return static_cast<int>(k);
  throw core::InvariantError(core::str("no selection '", name, "'"));
}

inline int wall_index(const core::State& s, const std::string& name) {
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (s.walls[w].name == name) return static_cast<int>(w);
  throw core::InvariantError(core::str("no wall '", name, "'"));
}

// Force where the curve first reaches strain e (linear interpolation); NaN if it never does.
inline double force_at(const std::vector<double>& strain, const std::vector<double>& force, double e) {
  for (std::size_t i = 1; i < strain.size(); ++i)
    if (strain[i] >= e && strain[i - 1] < e) {
      const double u = (e - strain[i - 1]) / (strain[i] - strain[i - 1]);
      return force[i - 1] + u * (force[i] - force[i - 1]);
    }
  return std::nan("");
}

inline nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The reference point of wall w in a report row.
inline core::Vec3 wall_origin(const ReportRowLayout& L, const std::vector<double>& row, int w) {
  return core::Vec3(row[L.wall(w, ReportRowLayout::kOrigin)], row[L.wall(w, ReportRowLayout::kOrigin + 1)],
                    row[L.wall(w, ReportRowLayout::kOrigin + 2)]);
}

// The row a test measures from: the last one before the stage (a stage's end always has a row);
// rows.size() if the stage never began.
inline std::size_t reference_row(const std::vector<std::vector<double>>& rows, int stage) {
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i][ReportRowLayout::kStage] >= stage) return i == 0 ? 0 : i - 1;
  return rows.size();
}

}  // namespace dem::cases
