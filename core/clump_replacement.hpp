// Spheres replaced by clumps (the paper's procedure: generate and settle spheres, then put a
// crushed-limestone clump in place of each). Each owned sphere body becomes a clump of one
// template: centre of mass at the sphere's centre, velocity and spin kept, a uniformly random
// orientation drawn from the counter-based RNG keyed by (seed, gid) — so the same clumps appear
// on any rank count — and a scale that gives the clump the sphere's volume (the template's mass
// volume, MODELS.md c.1) or makes its bounding radius the sphere's radius. Mass and inertia come
// from the template and the body's material density. Contact histories of the replaced bodies
// are dropped and the next step rebuilds the neighbour lists.
#pragma once
#include <functional>
#include <cstdint>

#include "core/state.hpp"

namespace dem::core {

enum class ClumpMatch { volume, bounding_radius };

// Scale of the clump that replaces a sphere of radius r (template t).
double replacement_scale(const ClumpTemplate& t, ClumpMatch match, double r);
// Uniform random rotation (Shoemake 1992, "Uniform random rotations") from the counter RNG.
Quat random_orientation(std::uint64_t seed, Gid gid);
// Replaces the owned spheres from body first_body on (those for which `only` holds, when given);
// returns how many. tmpl must not be the sphere template.
std::size_t replace_spheres_with_clumps(State& state, int tmpl, ClumpMatch match,
                                        std::uint64_t seed, std::size_t first_body = 0,
                                        const std::function<bool(Gid)>& only = {});

}  // namespace dem::core
