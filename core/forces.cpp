#include "core/forces.hpp"

#include <algorithm>

#include <array>
#include <cmath>

#include "core/linear_contact.hpp"

namespace dem::core {

namespace {
// Velocity of a body's material point p (MODELS.md c.2).
inline Vec3 point_velocity(const BodyStore& b, int i, const Vec3& p) {
  return b.v[i] + b.w[i].cross(p - b.x[i]);
}
}  // namespace

void compute_bond_forces(State& s) {
  const PebbleStore& pb = s.pebbles;
  const BodyStore& bd = s.bodies;
  BondList& bl = s.bonds;
  for (std::size_t k = 0; k < bl.size(); ++k) {
    Bond& bond = bl.bonds[k];
    if (bond.state != BondState::kBonded) continue;
    const int i = bl.pebble1[k], j = bl.pebble2[k];
    const Vec3 d = pb.x[j] - pb.x[i];
    const double dist = d.norm();
    const Vec3 nrm = d * (1.0 / dist);
    // Contact point in the middle of the gap or overlap, as for a contact (MODELS.md section 0).
    const Vec3 xc = pb.x[i] + (pb.r[i] + 0.5 * (dist - pb.r[i] - pb.r[j])) * nrm;
    const int b1 = pb.body[i], b2 = pb.body[j];
    const Vec3 rel_vel = point_velocity(bd, b2, xc) - point_velocity(bd, b1, xc);
    const BondModel& model = s.bond_models[bond.model];
    const Vec3 centre_vel = point_velocity(bd, b2, pb.x[j]) - point_velocity(bd, b1, pb.x[i]);
    const BondState st = parallel_bond_update(model, bl.section[k], nrm, rel_vel, centre_vel,
                                              bd.w[b2] - bd.w[b1], 0.5 * (bd.w[b1] + bd.w[b2]),
                                              s.dt, bond.h);
    if (st != BondState::kBonded) {
      if (static_cast<std::size_t>(b1) < bd.n_owned) {
        const BondStresses at = bond_stresses(model, bl.section[k], bond.h);
        s.bond_breaks.push_back({s.time, bond.key1, bond.key2, st, at.sigma, at.tau, xc});
      }
      bond.state = st;
      bond.h = BondHistory{};
      bl.slot[k] = {Vec3::Zero(), xc};
      bl.moment[k] = Vec3::Zero();
      continue;
    }
    bl.slot[k] = {bond.h.fs - bond.h.fn * nrm, xc};
    bl.moment[k] = bond.h.mt * nrm + bond.h.mb;
  }
}

void compute_wall_forces(State& s) {
  const PebbleStore& pb = s.pebbles;
  const BodyStore& bd = s.bodies;
  WallContactList& wl = s.wall_contacts;
  std::array<WallTouch, kMaxWallTouches> touches;
  std::array<WallTouchState, kMaxWallTouches> next;
  for (std::size_t e = 0; e < wl.size(); ++e) {
    const int i = wl.pebble[e];
    const Wall& wall = s.walls[wl.wall[e]];
    const std::span<const int> tris(wl.tri.data() + wl.tri_first[e],
                                    wl.tri_first[e + 1] - wl.tri_first[e]);
    const int nt = wall_touches(wall, tris, pb.x[i], pb.r[i], 0.0, touches);
    WallTouchState* old = &wl.touch[e * kMaxWallTouches];
    const int n_old = wl.n_touch[e];
    bool used[kMaxWallTouches] = {false, false, false, false};
    const int b = pb.body[i];
    const ContactLaw& law = s.laws.get(pb.material[i], wall.material);
    for (int k = 0; k < nt; ++k) {
      const WallTouch& t = touches[k];
      // Carry the history of the previous touch with the nearest normal (within 60 degrees).
      int best = -1;
      double best_dot = 0.5;
      for (int o = 0; o < n_old; ++o) {
        const double dot = old[o].normal.dot(t.normal);
        if (!used[o] && dot > best_dot) best = o, best_dot = dot;
      }
      next[k].h = best >= 0 ? old[best].h : ContactHistory{};
      if (best >= 0) used[best] = true;
      next[k].normal = t.normal;
      // Tunnelling of a sphere: its centre behind the wall surface (overlap > radius). Not for
      // clumps: a pebble of a clump may lie deep in a wall (just after spheres were replaced by
      // clumps), and a clump straddling a convex edge of a mesh (a box rim meeting a flange) can
      // touch it from a side its centre is not on.
      if (bd.tmpl[b] == kSphereTemplate && (bd.x[b] - t.point).dot(t.normal) < 0.0)
        s.faults.raise("body ", bd.gid[b], " passed through wall '", wall.name,
                       "' (its centre is behind the wall); reduce the time step or the wall speed");
      const Vec3 xc = t.point + 0.5 * t.gap * t.normal;  // middle of the overlap
      ContactGeometry g;
      g.normal = t.normal;
      g.overlap = -t.gap;
      g.rel_vel = point_velocity(bd, b, xc) - wall.surface_velocity(t.point);
      g.kn = linear_kn_wall(law.emod, pb.r[i]);
      g.c_crit = law.damp_normal > 0.0 || law.damp_shear > 0.0 ? 2.0 * std::sqrt(bd.mass[b] * g.kn)
                                                               : 0.0;  // read only with dashpots
      wl.slot_force[e * kMaxWallTouches + k] = linear_contact_force(law, g, s.dt, next[k].h);
      wl.slot_point[e * kMaxWallTouches + k] = xc;
    }
    for (int k = 0; k < nt; ++k) old[k] = next[k];
    wl.n_touch[e] = static_cast<unsigned char>(nt);
  }
}

void gather_forces(State& s) {
  BodyStore& bd = s.bodies;
  const PairList& pl = s.pairs;
  const WallContactList& wl = s.wall_contacts;
  const bool scaled = std::any_of(s.materials.begin(), s.materials.end(),
                                  [](const Material& m) { return m.mass_scale != 1.0; });
  if (pl.body_sum.size() != bd.size())
    throw InvariantError("gather: the bodies changed since pass 1 summed the pair forces");
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const Vec3 xb = bd.x[b];
    // The pairs, summed by pass 1 in the canonical order.
    Vec3 f = pl.body_sum[b].force, t = pl.body_sum[b].torque;
    for (int e = wl.body_first[b]; e < wl.body_first[b + 1]; ++e) {
      for (int k = 0; k < wl.n_touch[e]; ++k) {
        const Vec3& force = wl.slot_force[e * kMaxWallTouches + k];
        f += force;
        t += (wl.slot_point[e * kMaxWallTouches + k] - xb).cross(force);
      }
    }
    // Bonds in bond-key order; side 0 (pebble 1) gets the opposite of the force and moment.
    const BondList& bl = s.bonds;
    for (int e = bl.body_first[b]; e < bl.body_first[b + 1]; ++e) {
      const int k = bl.entry[e] >> 1;
      const BondSlot& slot = bl.slot[k];
      const Vec3 m = (slot.point - xb).cross(slot.force) + bl.moment[k];
      if (bl.entry[e] & 1) {
        f += slot.force;
        t += m;
      } else {
        f -= slot.force;
        t -= m;
      }
    }
    // Gravity on the true mass (a density-scaled body moves with mass x mass_scale).
    const double weight_mass = scaled ? bd.mass[b] / s.materials[bd.material[b]].mass_scale : bd.mass[b];
    bd.f[b] = f + weight_mass * s.gravity + bd.f_applied[b];
    bd.t[b] = t + bd.t_applied[b];
  }
}

namespace {

// The exact sums behind the wall reactions: per wall force (3), torque (3), contact stiffness and
// normal force, or (servo_only) just the last two for the walls under servo control, an eighth
// of the data for the reduction of every step.
void reduce_walls(State& s, Collectives& collectives, bool servo_only) {
  const std::size_t nw = s.walls.size();
  if (nw == 0) return;
  constexpr int kFull = 8, kServo = 2;
  std::vector<int> slot(nw, -1);  // first sum of each reduced wall
  int n_sums = 0;
  for (std::size_t w = 0; w < nw; ++w)
    if (!servo_only || (w < s.servos.size() && s.servos[w].active))
      slot[w] = n_sums, n_sums += servo_only ? kServo : kFull;
  if (n_sums == 0) return;
  const int stiffness = servo_only ? 0 : 6, normal = stiffness + 1;
  std::vector<ExactSum> sums(n_sums);
  const WallContactList& wl = s.wall_contacts;
  const PebbleStore& pb = s.pebbles;
  for (std::size_t e = 0; e < wl.size(); ++e) {
    const int w = wl.wall[e];
    if (slot[w] < 0) continue;
    ExactSum* sum = &sums[slot[w]];
    const Wall& wall = s.walls[w];
    for (int k = 0; k < wl.n_touch[e]; ++k) {
      const Vec3& on_pebble = wl.slot_force[e * kMaxWallTouches + k];
      if (!servo_only) {
        const Vec3 force = -on_pebble;  // reaction on the wall
        const Vec3 torque = (wl.slot_point[e * kMaxWallTouches + k] - wall.origin).cross(force);
        for (int c = 0; c < 3; ++c) sum[c].add(force[c]), sum[3 + c].add(torque[c]);
      }
      const ContactLaw& law = s.laws.get(pb.material[wl.pebble[e]], wall.material);
      sum[stiffness].add(linear_kn_wall(law.emod, pb.r[wl.pebble[e]]));
      // Pressing on the wall: the force on the pebble along the normal (wall -> pebble).
      sum[normal].add(on_pebble.dot(wl.touch[e * kMaxWallTouches + k].normal));
    }
  }
  collectives.sum_exact(sums);
  for (std::size_t w = 0; w < nw; ++w) {
    if (slot[w] < 0) continue;
    const ExactSum* sum = &sums[slot[w]];
    if (!servo_only)
      for (int c = 0; c < 3; ++c) {
        s.walls[w].force[c] = sum[c].value();
        s.walls[w].torque[c] = sum[3 + c].value();
      }
    s.walls[w].contact_stiffness = sum[stiffness].value();
    s.walls[w].normal_force = sum[normal].value();
  }
}

}  // namespace

void reduce_wall_reactions(State& s, Collectives& collectives) { reduce_walls(s, collectives, false); }

void reduce_servo_inputs(State& s, Collectives& collectives) { reduce_walls(s, collectives, true); }

}  // namespace dem::core
