// Turns a validated CaseConfig into the initial State: materials and the contact-law table,
// walls (meshes read and checked), bodies from their generators with global ids in generation
// order. Every rank builds the same full set (generators are rank-independent); the Halo then
// keeps on each rank what it owns. Problems found here (a mesh that cannot be read, a packing
// that does not fit) are InputErrors naming the config entry.
// Templates come first (template 0 is the sphere, then [[templates]] in order); a [[bodies]]
// group with `clump` generates its spheres and replaces them at once (core/clump_replacement).
#pragma once
#include <algorithm>
#include <vector>

#include "cases/template_builder.hpp"
#include "core/clump_replacement.hpp"
#include "core/state.hpp"
#include "io/case_config.hpp"

namespace dem::cases {

// A [[selections]] entry resolved to the sorted gids of its bodies (replicated on every rank).
struct Selection {
  std::string name;
  std::vector<core::Gid> gids;
  bool contains(core::Gid g) const { return std::binary_search(gids.begin(), gids.end(), g); }
};

// A [[bodies]] group that enters the run as a stage begins (insert_at_stage): its bodies and
// bonds, generated with the others (so gids and selections do not depend on when), held back.
struct PendingGroup {
  int stage = -1;
  core::BodyStore bodies;
  std::vector<core::Bond> bonds;
};

// What the builder reports besides the state (each optional).
struct BuildOutputs {
  std::vector<TemplateReport> templates;
  std::vector<Selection> selections;
  std::vector<PendingGroup> pending;
  std::vector<std::pair<core::Gid, core::Gid>> group_gids;  // [first, last) per [[bodies]] group
};

// Groups with insert_at_stage are moved out of the state into out.pending.
core::State build_state(const io::CaseConfig& config, BuildOutputs* out = nullptr);
// Puts a held-back group into the run as its stage begins: its bodies on rank 0 (the next
// rebuild migrates them to their owners), its bonds on every rank (each keeps those of its
// bodies). Contact histories are kept; the lists are rebuilt at the next step.
void insert_group(core::State& state, const PendingGroup& group, bool root);
// Whether wall w is active during stage k: the last of stages 0..k that switches it, else its
// [[walls]] value (k < 0: before the first stage), so a restart finds it without a checkpoint.
bool wall_active_in_stage(const io::CaseConfig& config, int stage, std::size_t wall);
// The template id of a replacement and its match rule (the name was checked by the reader).
int template_id(const core::State& state, const std::string& name);
core::ClumpMatch clump_match(const io::ClumpReplacement& r);
// Materials of a stage: the case's materials with the stage's overrides applied.
std::vector<core::Material> stage_materials(const io::CaseConfig& config,
                                            const io::StageConfig& stage);

}  // namespace dem::cases
