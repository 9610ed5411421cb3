#include "cases/snapshot_records.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dem::cases {
namespace {

void add_contact(ContactRecords& out, const core::Vec3& end1, const core::Vec3& end2,
                 const core::ContactForces& h, const core::Vec3& force, const core::Vec3& point,
                 int wall) {
  append(out.ends, end1);
  append(out.ends, end2);
  out.normal_force.push_back(h.fn);
  out.shear_force.push_back(h.fs.norm());
  append(out.force, force);
  append(out.point, point);
  out.wall.push_back(wall);
}

}  // namespace

PebbleRecords pebble_records(const core::State& s) {
  const core::PebbleStore& pb = s.pebbles;
  PebbleRecords out;
  for (std::size_t i = 0; i < pb.n_owned; ++i) {
    const int b = pb.body[i];
    out.gid.push_back(s.bodies.gid[b]);
    out.radius.push_back(pb.r[i]);
    const double half_turn = std::acos(std::min(1.0, std::fabs(s.bodies.q[b].w())));
    out.angle.push_back(2.0 * half_turn * 180.0 / std::numbers::pi);
    append(out.position, pb.x[i]);
    append(out.velocity, s.bodies.v[b]);
    append(out.spin, s.bodies.w[b]);
  }
  return out;
}

ContactRecords contact_records(const core::State& s) {
  const core::PebbleStore& pb = s.pebbles;
  const core::PairList& pl = s.pairs;
  ContactRecords out;
  const std::size_t n_csr = pl.first.empty() ? 0 : pl.first.size() - 1;
  for (std::size_t i = 0; i < n_csr; ++i) {
    if (static_cast<std::size_t>(pb.body[i]) >= s.bodies.n_owned) continue;  // the owner writes
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p)
      if (pl.touching[p]) {
        const int j = pl.partner[p];
        add_contact(out, pb.x[i], pb.x[j], pl.history[p], pl.force[p],
                    core::pair_contact(pb.x[i], pb.r[i], pb.x[j], pb.r[j]).point, -1);
      }
  }
  const core::WallContactList& wl = s.wall_contacts;
  for (std::size_t e = 0; e < wl.size(); ++e) {
    for (int k = 0; k < wl.n_touch[e]; ++k) {
      const std::size_t t = e * core::kMaxWallTouches + k;
      add_contact(out, wl.slot_point[t], pb.x[wl.pebble[e]], wl.touch[t].h, wl.slot_force[t],
                  wl.slot_point[t], wl.wall[e]);
    }
  }
  return out;
}

BondRecords bond_records(const core::State& s) {
  const core::PebbleStore& pb = s.pebbles;
  const core::BondList& bl = s.bonds;
  BondRecords out;
  if (bl.pebble1.size() != bl.size()) return out;  // per-step arrays not made yet
  for (std::size_t k = 0; k < bl.size(); ++k) {
    const int i = bl.pebble1[k], j = bl.pebble2[k];
    if (!core::of_owned_body(pb, i, s.bodies.n_owned)) continue;  // the owner writes
    const core::Bond& bond = bl.bonds[k];
    append(out.ends, pb.x[i]);
    append(out.ends, pb.x[j >= 0 ? j : i]);  // a broken bond whose far pebble is off this rank: a point
    out.normal_force.push_back(bond.h.fn);
    // kn A (R1 + R2) = E A (core/parallel_bond.hpp, eq 12a).
    out.axial_strain.push_back(j < 0 ? 0.0 : bond.h.fn / (bl.section[k].kn_area * (pb.r[i] + pb.r[j])));
    out.broken.push_back(bond.state != core::BondState::kBonded ? 1 : 0);
    out.state.push_back(static_cast<std::uint8_t>(bond.state));
  }
  return out;
}

}  // namespace dem::cases
