// PFC linear parallel bond (`linearpbond`; paper eqs 11a-14; MODELS.md b.1-b.4). A cylinder of
// cement of radius Rb = lambda min(R1, R2) between two pebbles carries a force and a moment,
// linearly elastic and incremental, until its peripheral stress reaches the strength:
//   A = pi Rb^2, I = pi Rb^4 / 4, J = 2 I;   kn = E / (R1 + R2), ks = kn / kappa   (eqs 11a, 12a)
//   Fn += kn A du_n (the centres' move along the mean of the last and new normal),
//   Fs -= ks A du_s,  Mt -= ks J dth_t,  Mb -= kn I dth_b         (b.2)
//   sigma = Fn / A + beta |Mb| Rb / I,  tau = |Fs| / A + beta |Mt| Rb / J          (eqs 13-14)
//   tension break if sigma >= sigma_c, else shear break if tau >= c - (Fn / A) tan(phi)  (b.4)
// Fn > 0 is tension; the force on pebble 2 is -Fn n + Fs, the pair moment on body 2 Mt n + Mb,
// pebble 1 gets the opposites. Stored Fs and Mb turn with the pair each step (objectivity, the
// better variant of MODELS.md a.3.1): by the rotation that takes the last normal to the new one
// and by the pair's mean spin about the normal, then projected on the tangent plane at their
// magnitude; so a bonded pair turned rigidly (a geogrid bar as the sheet sags, the hanging
// cantilever) keeps its forces attached to its bodies. Mt is a scalar along n. The linear
// contact of the same pebbles acts alongside (the pair kernel), bonded or not.
#pragma once
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "core/types.hpp"

namespace dem::core {

// Parameters of one bond model (`pb_*` in PFC). Units: Pa, Pa, -, rad, -.
struct BondModel {
  std::string name;
  double emod = 0.0;                // bond effective modulus E (pb_emod)
  double kratio = 1.0;              // kn / ks (pb_kratio)
  double tensile_strength = 0.0;    // sigma_c (pb_ten)
  double cohesion = 0.0;            // c (pb_coh)
  double friction_angle = 0.0;      // phi, radians (pb_fa)
  double radius_multiplier = 1.0;   // lambda (pb_rmul)
  double moment_factor = 1.0;       // beta (pb_mcf)
};

// Section properties and spring constants of one bond (b.1), from the pebble radii.
struct BondSection {
  double radius, area, inertia, polar;  // Rb, A, I, J
  double kn_area, ks_area;              // kn A, ks A (N/m)
  double k_twist, k_bend;               // ks J, kn I (N m / rad)
  double tan_friction;                  // tan(phi), once per bond rather than every step
};

inline BondSection bond_section(const BondModel& m, double r1, double r2) {
  BondSection s;
  s.radius = m.radius_multiplier * std::fmin(r1, r2);
  s.area = std::numbers::pi * s.radius * s.radius;
  s.inertia = 0.25 * std::numbers::pi * s.radius * s.radius * s.radius * s.radius;
  s.polar = 2.0 * s.inertia;
  const double kn = m.emod / (r1 + r2);
  const double ks = kn / m.kratio;
  s.kn_area = kn * s.area;
  s.ks_area = ks * s.area;
  s.k_twist = ks * s.polar;
  s.k_bend = kn * s.inertia;
  s.tan_friction = std::tan(m.friction_angle);
  return s;
}

enum class BondState : std::uint8_t { kBonded = 3, kBrokenTension = 1, kBrokenShear = 2 };

struct BondHistory {
  Vec3 fs = Vec3::Zero();      // shear force on pebble 2
  Vec3 mb = Vec3::Zero();      // bending moment on body 2
  Vec3 normal = Vec3::Zero();  // normal of the last step (zero before the first)
  double fn = 0.0;             // normal force, tension positive
  double mt = 0.0;             // twisting moment on body 2 along n
};

struct BondStresses {
  double sigma, tau, shear_strength;  // peripheral normal and shear stress; c - sigma_n tan(phi)
};

inline BondStresses bond_stresses(const BondModel& m, const BondSection& s, const BondHistory& h) {
  const double sigma_n = h.fn / s.area;
  return {sigma_n + m.moment_factor * h.mb.norm() * s.radius / s.inertia,
          h.fs.norm() / s.area + m.moment_factor * std::fabs(h.mt) * s.radius / s.polar,
          m.cohesion - sigma_n * s.tan_friction};
}

// Elastic energy stored in the bond springs (for energy balances).
inline double bond_strain_energy(const BondSection& s, const BondHistory& h) {
  return 0.5 * (h.fn * h.fn / s.kn_area + h.fs.squaredNorm() / s.ks_area +
                h.mt * h.mt / s.k_twist + h.mb.squaredNorm() / s.k_bend);
}

// Keeps a stored tangent vector in the plane normal to n at its previous magnitude (a.3.1).
inline void keep_tangent(Vec3& t, const Vec3& n) {
  const double old2 = t.squaredNorm();
  if (old2 == 0.0) return;
  t -= t.dot(n) * n;
  const double new2 = t.squaredNorm();
  if (new2 > 0.0) t *= std::sqrt(old2 / new2);
}

// Turns a stored tangent vector with the pair: t += dtheta x t, dtheta = n_old x n (the normal's
// turn) + (spin_n dt) n (the mean spin about n), then back on the tangent plane at its magnitude.
inline void turn_with_pair(Vec3& t, const Vec3& dtheta, const Vec3& n) {
  if (t.squaredNorm() == 0.0) return;
  t += dtheta.cross(t);
  keep_tangent(t, n);
}

// One step of an intact bond: rel_vel = velocity of pebble 2 minus pebble 1 at the contact point,
// centre_vel = velocity of pebble 2's centre minus pebble 1's, rel_spin = omega2 - omega1,
// mean_spin = (omega1 + omega2) / 2. Updates h; returns the new state
// (kBonded, or the break mode, in which case h holds the forces at failure and the caller zeroes
// them).
inline BondState parallel_bond_update(const BondModel& m, const BondSection& s, const Vec3& n,
                                      const Vec3& rel_vel, const Vec3& centre_vel,
                                      const Vec3& rel_spin,
                                      const Vec3& mean_spin, double dt, BondHistory& h) {
  const Vec3 n_old = h.normal.squaredNorm() > 0.0 ? h.normal : n;
  const Vec3 dtheta = n_old.cross(n) + (mean_spin.dot(n) * dt) * n;
  turn_with_pair(h.fs, dtheta, n);
  turn_with_pair(h.mb, dtheta, n);
  h.normal = n;
  // The normal force follows the change of the centres' distance: their relative move along the
  // mean of the last and the new normal. (|d1| - |d0| = du . (d1 + d0) / (|d1| + |d0|), so the
  // mean normal is exact to second order. The new normal alone adds |du_s|^2 / 2L of spurious
  // stretch for each step's transverse move du_s: a tension that grew every step of a vibrating
  // sheet, up to 0.14 mm of stretch, a third of the breaking stretch, in the d45 footing bed.)
  const Vec3 mid = n_old + n;
  const double mid2 = mid.squaredNorm();
  const double un_centres = centre_vel.dot(mid2 > 1e-12 ? Vec3(mid / std::sqrt(mid2)) : n);
  const double un = rel_vel.dot(n);
  const double wn = rel_spin.dot(n);
  h.fn += s.kn_area * un_centres * dt;
  h.fs -= (s.ks_area * dt) * (rel_vel - un * n);
  h.mt -= s.k_twist * wn * dt;
  h.mb -= (s.k_bend * dt) * (rel_spin - wn * n);
  const BondStresses st = bond_stresses(m, s, h);
  if (st.sigma >= m.tensile_strength) return BondState::kBrokenTension;
  if (st.tau >= st.shear_strength) return BondState::kBrokenShear;
  return BondState::kBonded;
}

}  // namespace dem::core
