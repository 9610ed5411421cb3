// Pass 1 for pebble pairs (DESIGN.md "One time step"): the linear contact law
// (core/linear_contact.hpp, MODELS.md a.1-a.4) on every touching pair of the Verlet list, into
// the pair's slot; side 1's sums pebble by pebble in CSR order. The per-pair constants come from
// the rebuild (update_pair_constants).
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
  const std::size_t n = pb.size();
  const double dt = s.dt;
  // Raw pointers in locals: the stores to `touching` (unsigned char, which may alias anything)
  // would otherwise make the compiler reload every vector's data pointer after each of them.
  const Vec3* px = pb.x.data();
  const double* pr = pb.r.data();
  const int* pbody = pb.body.data();
  const int* pmat = pb.material.data();
  const Vec3* bx = bd.x.data();
  const Vec3* bv = bd.v.data();
  const Vec3* bw = bd.w.data();
  const int* first = pl.first.data();
  const int* partner = pl.partner.data();
  ContactForces* history = pl.history.data();
  unsigned char* touching = pl.touching.data();
  PairSlot* slot = pl.slot.data();
  const PairStiffness* stiffness = pl.stiffness.data();
  const int* partner_body = pl.partner_body.data();
  const double* radius_sum = pl.radius_sum.data();
  if (pl.stiffness.size() != pl.size() || pl.partner_body.size() != pl.size() ||
      pl.radius_sum.size() != pl.size())
    throw InvariantError("pair forces: the pair constants were not formed at the last rebuild");
  if (pl.side1_force.size() != n || pl.side1_torque.size() != n)
    throw InvariantError("pair forces: the pebbles changed since the pair list was built");
  const int n_pairs = static_cast<int>(pl.size());
  for (const int i : pl.side1_pebbles) {
    const Vec3 xi = px[i];
    const double ri = pr[i];
    const int bi = pbody[i];
    const int mi = pmat[i];
    const Vec3 x1 = bx[bi];
    const Vec3 v1 = bv[bi], w1 = bw[bi];
    Vec3 f_side1 = Vec3::Zero(), t_side1 = Vec3::Zero();
    const int p_end = first[i + 1];
    for (int p = first[i]; p < p_end; ++p) {
      // The partners are scattered: fetch the position and the body's velocities 16 pairs ahead
      // (with partner_body there is no dependent load to wait for: W1 100k pair_forces -8 %).
      if (p + 16 < n_pairs) {
        __builtin_prefetch(&px[partner[p + 16]]);
        __builtin_prefetch(&bv[partner_body[p + 16]]);
        __builtin_prefetch(&bw[partner_body[p + 16]]);
      }
      const int j = partner[p];
      const Vec3 d = px[j] - xi;
      const double rsum = radius_sum[p];  // ri + pr[j], without the random load
      const double dist2 = d.squaredNorm();
      if (dist2 >= rsum * rsum) {
        if (touching[p]) {  // separation: history ends, the slot adds nothing from now on
          touching[p] = 0;
          history[p] = ContactForces{};
          slot[p] = {Vec3::Zero(), Vec3::Zero()};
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
      const PairContact c = pair_contact(xi, ri, d, rsum, dist);
      const Vec3& xc = c.point;
      const ContactLaw& law = s.laws.get(mi, pmat[j]);
      const Vec3 lever1 = xc - x1, lever2 = xc - bx[bj];  // contact point from each centre
      ContactGeometry g;
      g.normal = c.normal;
      g.overlap = c.overlap;
      g.rel_vel = (bv[bj] + bw[bj].cross(lever2)) - (v1 + w1.cross(lever1));
      g.kn = stiffness[p].kn;
      g.c_crit = stiffness[p].c_crit;
      bool slipping;
      const Vec3 force = linear_contact_force(law, g, dt, history[p], slipping);
      slot[p] = {force, lever2.cross(force)};
      touching[p] = ContactHistory::kTouching | (slipping ? ContactHistory::kSlipping : 0);
      f_side1 -= force;
      t_side1 -= lever1.cross(force);
    }
    pl.side1_force[i] = f_side1;
    pl.side1_torque[i] = t_side1;
  }
}

}  // namespace dem::core
