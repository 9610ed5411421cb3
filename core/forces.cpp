#include "core/forces.hpp"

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

void compute_pair_forces(State& s) {
  const PebbleStore& pb = s.pebbles;
  const BodyStore& bd = s.bodies;
  PairList& pl = s.pairs;
  const std::size_t n = pb.size();
  const double dt = s.dt;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = pb.x[i];
    const double ri = pb.r[i];
    const int bi = pb.body[i];
    const int mi = pb.material[i];
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p) {
      const int j = pl.partner[p];
      const Vec3 d = pb.x[j] - xi;
      const double rsum = ri + pb.r[j];
      const double dist2 = d.squaredNorm();
      ContactHistory& h = pl.history[p];
      if (dist2 >= rsum * rsum) {
        if (h.flags) h = ContactHistory{};
        continue;
      }
      const double dist = std::sqrt(dist2);
      if (dist == 0.0) {
        s.faults.raise("pebbles ", pb.key[i] >> 16, ":", pb.key[i] & 0xffff, " and ",
                       pb.key[j] >> 16, ":", pb.key[j] & 0xffff,
                       " have coincident centres; check the initial packing");
        continue;
      }
      const int bj = pb.body[j];
      const Vec3 nrm = d / dist;
      const double overlap = rsum - dist;
      const Vec3 xc = xi + (ri - 0.5 * overlap) * nrm;  // middle of the overlap
      const ContactLaw& law = s.laws.get(mi, pb.material[j]);
      ContactGeometry g;
      g.normal = nrm;
      g.overlap = overlap;
      g.rel_vel = point_velocity(bd, bj, xc) - point_velocity(bd, bi, xc);
      g.kn = linear_kn_pair(law.emod, ri, pb.r[j]);
      g.mass_eff = bd.mass[bi] * bd.mass[bj] / (bd.mass[bi] + bd.mass[bj]);
      pl.slot_force[p] = linear_contact_force(law, g, dt, h);
      pl.slot_point[p] = xc;
    }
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
      if (t.gap < -pb.r[i])
        s.faults.raise("body ", bd.gid[b], " passed through wall '", wall.name,
                       "' (overlap > radius); reduce the time step or the wall speed");
      const Vec3 xc = t.point + 0.5 * t.gap * t.normal;  // middle of the overlap
      ContactGeometry g;
      g.normal = t.normal;
      g.overlap = -t.gap;
      g.rel_vel = point_velocity(bd, b, xc) - wall.surface_velocity(t.point);
      g.kn = linear_kn_wall(law.emod, pb.r[i]);
      g.mass_eff = bd.mass[b];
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
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const Vec3 xb = bd.x[b];
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (int k = pl.gather_first[b]; k < pl.gather_first[b + 1]; ++k) {
      const int e = pl.gather_pair[k];
      const int p = e < 0 ? ~e : e;
      if (!(pl.history[p].flags & ContactHistory::kTouching)) continue;
      const Vec3 force = e < 0 ? Vec3(-pl.slot_force[p]) : pl.slot_force[p];
      f += force;
      t += (pl.slot_point[p] - xb).cross(force);
    }
    for (int e = wl.body_first[b]; e < wl.body_first[b + 1]; ++e) {
      for (int k = 0; k < wl.n_touch[e]; ++k) {
        const Vec3& force = wl.slot_force[e * kMaxWallTouches + k];
        f += force;
        t += (wl.slot_point[e * kMaxWallTouches + k] - xb).cross(force);
      }
    }
    bd.f[b] = f + bd.mass[b] * s.gravity;
    bd.t[b] = t;
  }
}

void reduce_wall_reactions(State& s, Collectives& collectives) {
  const std::size_t nw = s.walls.size();
  if (nw == 0) return;
  std::vector<ExactSum> sums(nw * 7);
  const WallContactList& wl = s.wall_contacts;
  const PebbleStore& pb = s.pebbles;
  for (std::size_t e = 0; e < wl.size(); ++e) {
    const int w = wl.wall[e];
    const Wall& wall = s.walls[w];
    for (int k = 0; k < wl.n_touch[e]; ++k) {
      const Vec3 force = -wl.slot_force[e * kMaxWallTouches + k];  // reaction on the wall
      const Vec3 torque = (wl.slot_point[e * kMaxWallTouches + k] - wall.origin).cross(force);
      for (int c = 0; c < 3; ++c) {
        sums[w * 7 + c].add(force[c]);
        sums[w * 7 + 3 + c].add(torque[c]);
      }
      const ContactLaw& law = s.laws.get(pb.material[wl.pebble[e]], wall.material);
      sums[w * 7 + 6].add(linear_kn_wall(law.emod, pb.r[wl.pebble[e]]));
    }
  }
  collectives.sum_exact(sums);
  for (std::size_t w = 0; w < nw; ++w) {
    for (int c = 0; c < 3; ++c) {
      s.walls[w].force[c] = sums[w * 7 + c].value();
      s.walls[w].torque[c] = sums[w * 7 + 3 + c].value();
    }
    s.walls[w].contact_stiffness = sums[w * 7 + 6].value();
  }
}

}  // namespace dem::core
