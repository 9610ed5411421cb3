// Bodies: the unit of ownership, migration and integration (DESIGN.md "Data model").
// Every particle is a rigid body of one or more spherical pebbles; a sphere is a one-pebble body
// whose template is kSphereTemplate scaled by its radius. Structure of arrays; owned bodies occupy
// [0, n_owned), ghosts (copies of bodies owned by another rank) follow.
// Velocities are leapfrog half-step values v^{n-1/2}, omega^{n-1/2} (world frame), as PFC's
// central-difference scheme (MODELS.md c.3). Units: SI.
#pragma once
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace dem::core {

// Degrees of freedom whose velocity is prescribed (held at the stored value, no force applied).
enum DofFlag : std::uint8_t {
  kFixVx = 1, kFixVy = 2, kFixVz = 4, kFixWx = 8, kFixWy = 16, kFixWz = 32,
  kFixTranslation = 7, kFixRotation = 56, kFixAll = 63
};

struct BodyStore {
  std::vector<Gid> gid;
  std::vector<Vec3> x;       // centre of mass
  std::vector<Quat> q;       // orientation, body (principal) frame -> world
  std::vector<Vec3> v;       // v^{n-1/2}
  std::vector<Vec3> w;       // omega^{n-1/2}, world frame
  // Angular momentum L^{n-1/2} about the centre of mass, world frame: the state of the rotation
  // of a clump (MODELS.md c.3); its w follows from it. Spheres (isotropic inertia) integrate w
  // directly and leave angmom unused. Whoever sets w of a clump calls sync_angular_momentum.
  std::vector<Vec3> angmom;
  std::vector<Vec3> f;       // resultant force of the current step (after gather, before damping)
  std::vector<Vec3> t;       // resultant moment about the centre of mass
  // Applied force and moment (world frame), added to the resultant every step (PFC force-app).
  std::vector<Vec3> f_applied, t_applied;
  std::vector<double> mass;
  std::vector<Vec3> inertia;  // principal moments of inertia
  std::vector<double> scale;  // template scale (the radius for a sphere)
  std::vector<int> tmpl;      // clump template id
  std::vector<int> material;
  std::vector<std::uint8_t> dof;  // DofFlag bits
  std::size_t n_owned = 0;

  std::size_t size() const { return gid.size(); }
  std::size_t n_ghost() const { return gid.size() - n_owned; }
  void resize(std::size_t n);
  // Appends a body at rest; returns its index.
  std::size_t append(Gid id, const Vec3& pos, double mass_, const Vec3& inertia_, double scale_,
                     int tmpl_, int material_);
  // Appends a copy of body k of another store (all its state); returns its index.
  std::size_t append_from(const BodyStore& other, std::size_t k);
  // Reorders every array by new_of_old-inverse: body new_index takes old index order[new_index].
  void permute(const std::vector<std::size_t>& order);
};

}  // namespace dem::core
