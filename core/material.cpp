#include "core/material.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace dem::core {

namespace {
ContactLaw law_of(const Material& m) {
  ContactLaw law;
  law.emod = m.emod;
  law.inv_kratio = 1.0 / m.kratio;
  law.sqrt_inv_kratio = std::sqrt(law.inv_kratio);
  law.friction = m.friction;
  law.damp_normal = m.damp_normal;
  law.damp_shear = m.damp_shear;
  law.dashpot_mode = m.dashpot_mode;
  law.normal_mode = m.normal_mode;
  law.defined = true;
  return law;
}
}  // namespace

int find_material(const std::vector<Material>& materials, const std::string& name) {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return static_cast<int>(i);
  return -1;
}

void ContactLawTable::build(const std::vector<Material>& materials,
                            const std::vector<PairOverride>& pairs) {
  n_ = static_cast<int>(materials.size());
  table_.assign(static_cast<std::size_t>(n_) * n_, ContactLaw{});
  for (int a = 0; a < n_; ++a) {
    for (int b = 0; b < n_; ++b) {
      const Material& ma = materials[a];
      const Material& mb = materials[b];
      if (a == b) table_[a * n_ + b] = law_of(ma);
      else if (mb.is_wall && !ma.is_wall) table_[a * n_ + b] = law_of(mb);
      else if (ma.is_wall && !mb.is_wall) table_[a * n_ + b] = law_of(ma);
    }
  }
  for (const PairOverride& p : pairs) {
    const int a = find_material(materials, p.a);
    const int b = find_material(materials, p.b);
    DEM_CHECK(a >= 0 && b >= 0, "pair override names an unknown material");
    table_[a * n_ + b] = law_of(p.law);
    table_[b * n_ + a] = law_of(p.law);
  }
}

}  // namespace dem::core
