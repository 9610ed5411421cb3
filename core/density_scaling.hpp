// Density scaling (PFC; MODELS.md g.2, "documented density scaling for quasi-static runs"): a
// material's mass_scale multiplies the mass and inertia its bodies move with, while gravity pulls
// on the true mass (core/forces.cpp). A stage may change it (docs/CONFIG.md, stage `materials`).
#pragma once
#include <cstddef>
#include <vector>

#include "core/body_store.hpp"
#include "core/clump_template.hpp"
#include "core/material.hpp"

namespace dem::core {

// Sets the mass and principal inertia of every body (owned and ghost) to what its material's
// inertial density gives, keeping its velocity and spin (a clump's angular momentum follows its
// new inertia): the change alters how a body answers forces from now on, not how it moves at
// this instant. Returns how many bodies changed.
std::size_t match_inertia_to_materials(BodyStore& bodies, const std::vector<ClumpTemplate>& templates,
                                       const std::vector<Material>& materials);

}  // namespace dem::core
