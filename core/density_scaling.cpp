#include "core/density_scaling.hpp"

#include <cmath>

#include "core/integrator.hpp"

namespace dem::core {

std::size_t match_inertia_to_materials(BodyStore& bd, const std::vector<ClumpTemplate>& templates,
                                       const std::vector<Material>& materials) {
  std::size_t changed = 0;
  for (std::size_t b = 0; b < bd.size(); ++b) {
    const BodyMass m =
        body_mass(templates[bd.tmpl[b]], materials[bd.material[b]].inertial_density(), bd.scale[b]);
    // The tolerance of the restart's mass check (cases/run_case.cpp): a body whose mass already
    // agrees is left as it is, bit for bit.
    if (std::fabs(bd.mass[b] - m.mass) <= 1e-9 * m.mass) continue;
    bd.mass[b] = m.mass;
    bd.inertia[b] = m.inertia;
    sync_angular_momentum(bd, b);
    ++changed;
  }
  return changed;
}

}  // namespace dem::core
