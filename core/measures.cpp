#include "core/measures.hpp"

#include "core/state_hash.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace dem::core {

Measures measure(const State& s, Collectives& col) {
  const BodyStore& bd = s.bodies;
  const PebbleStore& pb = s.pebbles;
  enum { kKinetic, kUnbalanced, kContactForce, kFreeMass, kFreeMv2, kSums };
  std::array<ExactSum, kSums> sums;
  std::int64_t n_bodies = 0, n_contacts = 0, n_wall = 0;
  double max_force = 0.0, max_speed2 = 0.0;
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const Vec3& i = bd.inertia[b];
    const Vec3 w_body = bd.q[b].conjugate() * bd.w[b];
    sums[kKinetic].add(0.5 * bd.mass[b] * bd.v[b].squaredNorm());
    sums[kKinetic].add(0.5 * (i[0] * w_body[0] * w_body[0] + i[1] * w_body[1] * w_body[1] +
                              i[2] * w_body[2] * w_body[2]));
    max_speed2 = std::max(max_speed2, bd.v[b].squaredNorm());
    if (bd.dof[b] == kFixAll) continue;
    ++n_bodies;
    sums[kUnbalanced].add(bd.f[b].norm());
    sums[kFreeMass].add(bd.mass[b]);
    sums[kFreeMv2].add(bd.mass[b] * bd.v[b].squaredNorm());
  }
  const PairList& pl = s.pairs;
  std::int64_t n_candidates = 0;
  for (std::size_t i = 0; i < pb.n_owned; ++i) {
    n_candidates += pl.first[i + 1] - pl.first[i];
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p) {
      if (!pl.touching[p]) continue;
      const double f = pl.force[p].norm();
      ++n_contacts;
      sums[kContactForce].add(f);
      max_force = std::max(max_force, f);
    }
  }
  const WallContactList& wl = s.wall_contacts;
  for (std::size_t e = 0; e < wl.size(); ++e) {
    for (int k = 0; k < wl.n_touch[e]; ++k) {
      const double f = wl.slot_force[e * kMaxWallTouches + k].norm();
      ++n_wall;
      sums[kContactForce].add(f);
      max_force = std::max(max_force, f);
    }
  }
  // Intact bonds count as contacts of the mean force (PFC: a bonded contact's force includes the
  // parallel bond's), once each, by the rank owning the body of the first pebble.
  std::int64_t n_bonds = 0;
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    if (s.bonds.bonds[k].state != BondState::kBonded ||
        !of_owned_body(pb, s.bonds.pebble1[k], bd.n_owned))
      continue;
    ++n_bonds;
    sums[kContactForce].add(s.bonds.slot[k].force.norm());
  }
  col.sum_exact(sums);
  Measures m;
  m.bodies = col.sum(n_bodies);
  m.contacts = col.sum(n_contacts);
  m.wall_contacts = col.sum(n_wall);
  m.candidate_pairs = col.sum(n_candidates);
  const std::int64_t pebbles = col.sum(static_cast<std::int64_t>(pb.n_owned));
  const double max_pebbles = col.max(static_cast<double>(pb.n_owned));
  m.imbalance = pebbles > 0 ? max_pebbles * col.size() / static_cast<double>(pebbles) : 1.0;
  m.kinetic_energy = sums[kKinetic].value();
  m.max_contact_force = col.max(max_force);
  m.max_speed = std::sqrt(col.max(max_speed2));
  const double free_mass = sums[kFreeMass].value();
  m.rms_speed = free_mass > 0.0 ? std::sqrt(sums[kFreeMv2].value() / free_mass) : 0.0;
  const std::int64_t all_contacts = m.contacts + m.wall_contacts + col.sum(n_bonds);
  m.mean_unbalanced_force = m.bodies > 0 ? sums[kUnbalanced].value() / m.bodies : 0.0;
  m.mean_contact_force = all_contacts > 0 ? sums[kContactForce].value() / all_contacts : 0.0;
  m.unbalanced_ratio = m.mean_contact_force > 0.0
                           ? m.mean_unbalanced_force / m.mean_contact_force
                           : std::numeric_limits<double>::infinity();
  m.coordination = m.bodies > 0 ? 2.0 * static_cast<double>(m.contacts) / m.bodies : 0.0;
  return m;
}

std::string state_hash(const State& s, Collectives& col) {
  const BodyStore& bd = s.bodies;
  StateHash h;
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const Vec3 &x = bd.x[b], &v = bd.v[b], &w = bd.w[b];
    const Quat& q = bd.q[b];
    const double record[13] = {x[0], x[1], x[2], q.w(), q.x(), q.y(), q.z(),
                               v[0], v[1], v[2], w[0], w[1], w[2]};
    h.add_record(bd.gid[b], record);
  }
  const StateHash global(col.sum_wrapping(h.sum()), col.sum_wrapping(h.count()));
  return global.hex();
}

}  // namespace dem::core
