// Turns a validated CaseConfig into the initial State: materials and the contact-law table,
// walls (meshes read and checked), bodies from their generators with global ids in generation
// order. Every rank builds the same full set (generators are rank-independent); the Halo then
// keeps on each rank what it owns. Problems found here (a mesh that cannot be read, a packing
// that does not fit) are InputErrors naming the config entry.
#pragma once
#include "core/state.hpp"
#include "io/case_config.hpp"

namespace dem::cases {

core::State build_state(const io::CaseConfig& config);
// Materials of a stage: the case's materials with the stage's overrides applied.
std::vector<core::Material> stage_materials(const io::CaseConfig& config,
                                            const io::StageConfig& stage);

}  // namespace dem::cases
