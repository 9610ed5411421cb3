// Pass 1 for pebble pairs (DESIGN.md "One time step"): the linear contact law
// (core/linear_contact.hpp, MODELS.md a.1-a.4) on every touching pair of the Verlet list, added
// into both bodies' sums in the canonical row order (core/pair_list.hpp). The per-pair constants
// come from the rebuild (update_pair_constants).
#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "core/forces.hpp"
#include "core/linear_contact.hpp"

namespace dem::core {

void update_pair_constants(State& s) {
  const PebbleStore& pb = s.pebbles;
  PairList& pl = s.pairs;
  pl.stiffness.resize(pl.size());
  pl.partner_body.resize(pl.size());
  pl.radius_sum.resize(pl.size());
  for (std::size_t i = 0; i < pb.size(); ++i) {
    const double ri = pb.r[i];
    const double m1 = s.bodies.mass[pb.body[i]];
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p) {
      const int j = pl.partner[p];
      const double rj = pb.r[j], rsum = ri + rj;
      pl.partner_body[p] = pb.body[j];
      pl.radius_sum[p] = rsum;
      const double m2 = s.bodies.mass[pb.body[j]];
      const ContactLaw& law = s.laws.get(pb.material[i], pb.material[j]);
      // kn = pi E* r_min^2 / (R1 + R2) (eqs 1-4) and m_c kn with m_c = m1 m2 / (m1 + m2), from
      // one division.
      const double r_min = ri < rj ? ri : rj;
      const double k0 = std::numbers::pi * law.emod * r_min * r_min / (rsum * (m1 + m2));
      pl.stiffness[p] = {k0 * (m1 + m2), 2.0 * std::sqrt(k0 * m1 * m2)};
    }
  }
}

void compute_pair_forces(State& s) {
  const PebbleStore& pb = s.pebbles;
  const BodyStore& bd = s.bodies;
  PairList& pl = s.pairs;
  const double dt = s.dt;
  if (pl.stiffness.size() != pl.size() || pl.partner_body.size() != pl.size() ||
      pl.radius_sum.size() != pl.size())
    throw InvariantError("pair forces: the pair constants were not formed at the last rebuild");
  if (pl.first.size() != pb.size() + 1)
    throw InvariantError("pair forces: the pebbles changed since the pair list was built");
  pl.body_sum.assign(bd.size(), BodySum{Vec3::Zero(), Vec3::Zero()});
  // Raw restrict pointers in locals: the stores into the body sums and to `touching` (unsigned
  // char, which may alias anything) would otherwise make the compiler reload every position and
  // velocity, and every vector's data pointer, after each of them.
  const Vec3* __restrict px = pb.x.data();
  const double* __restrict pr = pb.r.data();
  const int* __restrict pbody = pb.body.data();
  const int* __restrict pmat = pb.material.data();
  const Vec3* __restrict bx = bd.x.data();
  const Vec3* __restrict bv = bd.v.data();
  const Vec3* __restrict bw = bd.w.data();
  const int* __restrict first = pl.first.data();
  const int* __restrict partner = pl.partner.data();
  ContactForces* __restrict history = pl.history.data();
  unsigned char* __restrict touching = pl.touching.data();
  Vec3* __restrict pair_force = pl.force.data();
  BodySum* __restrict body_sum = pl.body_sum.data();
  const PairStiffness* __restrict stiffness = pl.stiffness.data();
  const int* __restrict partner_body = pl.partner_body.data();
  const double* __restrict radius_sum = pl.radius_sum.data();
  const int n_pairs = static_cast<int>(pl.size());
  for (const int i : pl.row_order) {
    const Vec3 xi = px[i];
    const double ri = pr[i];
    const int bi = pbody[i];
    const int mi = pmat[i];
    const Vec3 v1 = bv[bi], w1 = bw[bi];
    // The lever of a contact from a body's centre is the pebble's offset from it (zero for a
    // sphere) plus a n, the contact point from the pebble's centre (a1 = ri - overlap / 2 on
    // side 1, -(dist - a1) on side 2). Split so, a sphere's levers need no cross product, and
    // one n x F serves both moments.
    const Vec3 o1 = xi - bx[bi];
    const bool offset1 = o1[0] != 0.0 || o1[1] != 0.0 || o1[2] != 0.0;
    const Vec3 u1 = offset1 ? Vec3(v1 + w1.cross(o1)) : v1;  // velocity at the pebble's centre
    Vec3 f_side1 = Vec3::Zero(), t_side1 = Vec3::Zero();
    bool any = false;
    const int p_end = first[i + 1];
    for (int p = first[i]; p < p_end; ++p) {
      // The partners are scattered: fetch the position and the body's velocities 16 pairs ahead
      // (with partner_body there is no dependent load to wait for: W1 100k pair_forces -8 %).
      if (p + 16 < n_pairs) {
        __builtin_prefetch(&px[partner[p + 16]]);
        __builtin_prefetch(&bv[partner_body[p + 16]]);
        __builtin_prefetch(&bw[partner_body[p + 16]]);
        __builtin_prefetch(&body_sum[partner_body[p + 16]], 1);
      }
      const int j = partner[p];
      const Vec3 d = px[j] - xi;
      const double rsum = radius_sum[p];  // ri + pr[j], without the random load
      const double dist2 = d.squaredNorm();
      if (dist2 >= rsum * rsum) {
        if (touching[p]) {  // separation: history ends
          touching[p] = 0;
          history[p] = ContactForces{};
          pair_force[p] = Vec3::Zero();
        }
        continue;
      }
      const double dist = std::sqrt(dist2);
      if (dist == 0.0) {
        s.faults.raise("pebbles ", pb.key[i] >> 16, ":", pb.key[i] & 0xffff, " and ",
                       pb.key[j] >> 16, ":", pb.key[j] & 0xffff,
                       " have coincident centres; check the initial packing");
        continue;
      }
      const int bj = partner_body[p];  // not pbody[j]: one dependent random load less
      const ContactLaw& law = s.laws.get(mi, pmat[j]);
      // The contact point in the middle of the overlap (MODELS.md a.1), a1 along n from pebble i.
      const PairContact c = pair_contact(xi, ri, d, rsum, dist);
      ContactGeometry g;
      g.normal = c.normal;
      g.overlap = c.overlap;
      const Vec3& n = g.normal;
      const double a1 = ri - 0.5 * g.overlap, a2 = dist - a1;
      const Vec3 w2 = bw[bj];
      const Vec3 o2 = px[j] - bx[bj];
      const bool offset2 = o2[0] != 0.0 || o2[1] != 0.0 || o2[2] != 0.0;
      const Vec3 u2 = offset2 ? Vec3(bv[bj] + w2.cross(o2)) : bv[bj];
      // v2 + w2 x (o2 - a2 n) - v1 - w1 x (o1 + a1 n)
      g.rel_vel = (u2 - u1) - (a2 * w2 + a1 * w1).cross(n);
      g.kn = stiffness[p].kn;
      g.c_crit = stiffness[p].c_crit;
      bool slipping;
      const Vec3 force = linear_contact_force(law, g, dt, history[p], slipping);
      pair_force[p] = force;
      touching[p] = ContactHistory::kTouching | (slipping ? ContactHistory::kSlipping : 0);
      const Vec3 nxf = n.cross(force);
      Vec3 t2 = -a2 * nxf;  // (o2 - a2 n) x F
      if (offset2) t2 += o2.cross(force);
      body_sum[bj].force += force;  // side 2, as the pair comes
      body_sum[bj].torque += t2;
      f_side1 -= force;
      t_side1 -= a1 * nxf;  // the o1 x F part once for the row, below
      any = true;
    }
    if (any) {  // only rows that touch: a row of non-touching pairs adds not even a zero
      if (offset1) t_side1 += o1.cross(f_side1);  // -o1 x (sum of F)
      body_sum[bi].force += f_side1;
      body_sum[bi].torque += t_side1;
    }
  }
}

}  // namespace dem::core
