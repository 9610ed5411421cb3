#include "core/clump_replacement.hpp"

#include <cmath>
#include <numbers>

#include "core/counter_rng.hpp"
#include "core/integrator.hpp"

namespace dem::core {

double replacement_scale(const ClumpTemplate& t, ClumpMatch match, double r) {
  if (match == ClumpMatch::bounding_radius) return r / t.bounding_radius;
  return r * std::cbrt(4.0 / 3.0 * std::numbers::pi / t.volume);  // s^3 V = 4/3 pi r^3
}

Quat random_orientation(std::uint64_t seed, Gid gid) {
  const auto id = static_cast<std::uint64_t>(gid);
  const double u1 = counter_uniform(seed, kPurposeOrientation, id, 0);
  const double a = 2.0 * std::numbers::pi * counter_uniform(seed, kPurposeOrientation, id, 1);
  const double b = 2.0 * std::numbers::pi * counter_uniform(seed, kPurposeOrientation, id, 2);
  const double s1 = std::sqrt(1.0 - u1), s2 = std::sqrt(u1);
  return Quat(s2 * std::cos(b), s1 * std::sin(a), s1 * std::cos(a), s2 * std::sin(b));
}

std::size_t replace_spheres_with_clumps(State& s, int tmpl, ClumpMatch match, std::uint64_t seed,
                                        std::size_t first_body,
                                        const std::function<bool(Gid)>& only) {
  DEM_CHECK(tmpl > kSphereTemplate && tmpl < static_cast<int>(s.templates.size()),
            "replacement template ", tmpl);
  const ClumpTemplate& t = s.templates[tmpl];
  BodyStore& bd = s.bodies;
  std::size_t replaced = 0;
  for (std::size_t b = first_body; b < bd.n_owned; ++b) {
    if (bd.tmpl[b] != kSphereTemplate || (only && !only(bd.gid[b]))) continue;
    const double r = bd.scale[b];
    const double scale = replacement_scale(t, match, r);
    const BodyMass m = body_mass(t, s.materials[bd.material[b]].inertial_density(), scale);
    bd.scale[b] = scale;
    bd.tmpl[b] = tmpl;
    bd.mass[b] = m.mass;
    bd.inertia[b] = m.inertia;
    bd.q[b] = random_orientation(seed, bd.gid[b]);
    sync_angular_momentum(bd, b);
    ++replaced;
  }
  // The pebble layout changes: drop the lists (and so the histories) and rebuild next step.
  s.pairs = PairList{};
  s.wall_contacts = WallContactList{};
  layout_pebbles(s.pebbles, bd, s.templates);
  s.pebble_x_rebuild.assign(s.pebbles.x.begin(), s.pebbles.x.begin() + s.pebbles.n_owned);
  s.force_rebuild = true;
  return replaced;
}

}  // namespace dem::core
