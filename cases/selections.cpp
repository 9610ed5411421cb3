#include "cases/selections.hpp"

#include <limits>

#include "core/integrator.hpp"

namespace dem::cases {

void apply_selection_actions(core::State& s, const std::vector<Selection>& selections,
                             const io::StageConfig& stage) {
  core::BodyStore& bd = s.bodies;
  for (const Selection& sel : selections) {
    const auto it = stage.selection_actions.find(sel.name);
    if (it == stage.selection_actions.end()) continue;
    const io::SelectionAction& a = it->second;
    for (std::size_t b = 0; b < bd.n_owned; ++b) {
      if (!sel.contains(bd.gid[b])) continue;
      bd.dof[b] = a.fixed_dofs;
      for (int c = 0; c < 3; ++c) {
        if (a.fixed_dofs & (1u << c)) bd.v[b][c] = a.velocity[c];
        if (a.fixed_dofs & (8u << c)) bd.w[b][c] = a.spin[c];
      }
      core::sync_angular_momentum(bd, b);
    }
  }
}

std::vector<SelectionMeasure> measure_selections(const core::State& s,
                                                 const std::vector<Selection>& selections,
                                                 core::Collectives& col) {
  const core::BodyStore& bd = s.bodies;
  // Per selection: force, centre sum, and the count of its bodies in the run (a group inserted
  // at a later stage is not there yet: its mean centre is NaN until then).
  std::vector<core::ExactSum> sums(selections.size() * 7);
  for (std::size_t k = 0; k < selections.size(); ++k)
    for (std::size_t b = 0; b < bd.n_owned; ++b) {
      if (!selections[k].contains(bd.gid[b])) continue;
      for (int c = 0; c < 3; ++c) {
        sums[7 * k + c].add(bd.f[b][c]);
        sums[7 * k + 3 + c].add(bd.x[b][c]);
      }
      sums[7 * k + 6].add(1.0);
    }
  col.sum_exact(sums);
  std::vector<SelectionMeasure> out(selections.size());
  for (std::size_t k = 0; k < selections.size(); ++k) {
    const double count = sums[7 * k + 6].value();
    const double n = count > 0.0 ? count : std::numeric_limits<double>::quiet_NaN();
    for (int c = 0; c < 3; ++c) {
      out[k].force[c] = sums[7 * k + c].value();
      out[k].mean_x[c] = sums[7 * k + 3 + c].value() / n;
    }
  }
  return out;
}

}  // namespace dem::cases
