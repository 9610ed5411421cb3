#include "core/pebble_store.hpp"

#include <algorithm>

#include "core/errors.hpp"

namespace dem::core {

void layout_pebbles(PebbleStore& p, const BodyStore& bodies,
                    const std::vector<ClumpTemplate>& templates) {
  const std::size_t nb = bodies.size();
  p.body_first.resize(nb + 1);
  std::size_t n = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    p.body_first[b] = static_cast<int>(n);
    n += templates[bodies.tmpl[b]].size();
    if (b + 1 == bodies.n_owned) p.n_owned = n;
  }
  if (bodies.n_owned == 0) p.n_owned = 0;
  p.body_first[nb] = static_cast<int>(n);
  p.x.resize(n);
  p.r.resize(n);
  p.body.resize(n);
  p.key.resize(n);
  p.material.resize(n);
  p.r_max = 0.0;
  for (std::size_t b = 0; b < nb; ++b) {
    const ClumpTemplate& t = templates[bodies.tmpl[b]];
    DEM_CHECK(t.size() < kMaxPebblesPerBody, "template ", t.name, " has too many pebbles");
    for (int k = 0; k < t.size(); ++k) {
      const std::size_t i = p.body_first[b] + k;
      p.r[i] = t.pebble_radius[k] * bodies.scale[b];
      p.body[i] = static_cast<int>(b);
      p.key[i] = pebble_key(bodies.gid[b], k);
      p.material[i] = bodies.material[b];
      p.r_max = std::max(p.r_max, p.r[i]);
    }
  }
  update_pebble_positions(p, bodies, templates, 0, nb);
}

void update_pebble_positions(PebbleStore& p, const BodyStore& bodies,
                             const std::vector<ClumpTemplate>& templates, std::size_t first_body,
                             std::size_t last_body) {
  for (std::size_t b = first_body; b < last_body; ++b) {
    const int first = p.body_first[b];
    if (bodies.tmpl[b] == kSphereTemplate) {
      p.x[first] = bodies.x[b];
      continue;
    }
    // x_p = x + A(q) s r_p (MODELS.md c.2)
    const ClumpTemplate& t = templates[bodies.tmpl[b]];
    const Mat3 rot = bodies.q[b].toRotationMatrix();
    for (int k = 0; k < t.size(); ++k)
      p.x[first + k] = bodies.x[b] + rot * (bodies.scale[b] * t.pebble_pos[k]);
  }
}

}  // namespace dem::core
