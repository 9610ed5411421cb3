// PFC linear contact model with Coulomb friction (paper eqs 1-4; MODELS.md a.1-a.4).
// A pure function: the caller gives the contact geometry and relative velocity and the stored
// history; the kernel returns the force on piece 2 and the updated history.
//   kn = pi E* r^2 / L, r = min(R1, R2) (ball-ball) or R (ball-facet), L = R1 + R2 or R  (eqs 1-4)
//   ks = kn / kappa
//   normal: absolute Fn = kn * overlap, or incremental Fn -= kn * du_n (PFC lin_mode), no tension
//   shear: stored Fs kept in the tangent plane (project, rescale), Fs -= ks * du_s, |Fs| <= mu Fn
//   dashpots: Fn_d = -beta_n 2 sqrt(m_c kn) u_n, Fs_d = -beta_s 2 sqrt(m_c ks) u_s (dp_mode 0..3)
// Sign convention: n points from piece 1 to piece 2; Fn >= 0 is compression; the force on piece 2
// is F = (Fn + Fn_d) n + Fs + Fs_d; piece 1 gets -F.
#pragma once
#include <cmath>
#include <numbers>

#include "core/material.hpp"
#include "core/types.hpp"

namespace dem::core {

// What the law carries from one step to the next (32 B: the pair list keeps the flags apart).
struct ContactForces {
  Vec3 fs = Vec3::Zero();  // linear shear force (on piece 2)
  double fn = 0.0;         // linear normal force, compression positive
};

// The forces with their state: a wall touch, a checkpoint or migration record.
struct ContactHistory : ContactForces {
  unsigned char flags = 0; // kTouching | kSlipping
  static constexpr unsigned char kTouching = 1;
  static constexpr unsigned char kSlipping = 2;
};

struct ContactGeometry {
  Vec3 normal;       // unit, piece 1 -> piece 2
  double overlap;    // R1 + R2 - d (> 0 when touching)
  Vec3 rel_vel;      // velocity of piece 2 minus piece 1 at the contact point
  double kn;         // normal stiffness (eq 1)
  double c_crit;     // 2 sqrt(m_c kn), m_c = m1 m2 / (m1 + m2), or m for a wall contact (dashpots)
};

// kn from eqs 1-4 for two pebbles (r_wall <= 0 for a pebble pair).
inline double linear_kn_pair(double emod, double r1, double r2) {
  const double r = std::fmin(r1, r2);
  return std::numbers::pi * emod * r * r / (r1 + r2);
}
inline double linear_kn_wall(double emod, double r) { return std::numbers::pi * emod * r; }

// Returns the total force on piece 2, updates h and sets `slipping`. dt is the current time step.
[[gnu::always_inline]] inline Vec3 linear_contact_force(const ContactLaw& law,
                                                        const ContactGeometry& g, double dt,
                                                        ContactForces& h, bool& slipping) {
  const Vec3& n = g.normal;
  const double un = g.rel_vel.dot(n);
  const Vec3 us = g.rel_vel - un * n;
  const double kn = g.kn;
  const double ks = kn * law.inv_kratio;

  double fn;
  if (law.normal_mode == NormalForceMode::kAbsolute) {
    fn = kn * g.overlap;
  } else {
    fn = std::fmax(h.fn - kn * un * dt, 0.0);
  }

  // Keep the stored shear force in the current tangent plane at its previous magnitude (a.3.1).
  Vec3 fs = h.fs;
  const double fs_old2 = fs.squaredNorm();
  if (fs_old2 > 0.0) {
    fs -= fs.dot(n) * n;
    const double fs_new2 = fs.squaredNorm();
    if (fs_new2 > 0.0) fs *= std::sqrt(fs_old2 / fs_new2);
  }
  fs -= ks * dt * us;
  const double fs_max = law.friction * fn;
  const double fs2 = fs.squaredNorm();
  slipping = false;
  if (fs2 > fs_max * fs_max) {
    fs *= fs_max / std::sqrt(fs2);
    slipping = true;
  }
  h.fn = fn;
  h.fs = fs;

  Vec3 force = fn * n + fs;
  if (law.damp_normal > 0.0 || law.damp_shear > 0.0) {
    const double c_crit = g.c_crit;
    if (law.damp_normal > 0.0) {
      double fnd = -law.damp_normal * c_crit * un;
      if ((law.dashpot_mode & 1) && fn + fnd < 0.0) fnd = -fn;  // "no tension" modes 1 and 3
      force += fnd * n;
    }
    // 2 sqrt(m_c ks) = c_crit sqrt(1/kappa); off while sliding in dp_mode 2 and 3
    if (law.damp_shear > 0.0 && !((law.dashpot_mode & 2) && slipping))
      force -= (law.damp_shear * c_crit * law.sqrt_inv_kratio) * us;
  }
  return force;
}

// The same, with the flags kept in the history (wall touches, tests).
[[gnu::always_inline]] inline Vec3 linear_contact_force(const ContactLaw& law,
                                                        const ContactGeometry& g, double dt,
                                                        ContactHistory& h) {
  bool slipping;
  const Vec3 force = linear_contact_force(law, g, dt, h, slipping);
  h.flags = ContactHistory::kTouching | (slipping ? ContactHistory::kSlipping : 0);
  return force;
}

}  // namespace dem::core
