#include "cases/case_builder.hpp"

#include <cmath>
#include <map>
#include <numbers>

#include "core/counter_rng.hpp"
#include "core/geogrid.hpp"
#include "core/integrator.hpp"
#include "core/packing.hpp"
#include "core/tri_mesh.hpp"
#include "io/lammps_data.hpp"
#include "io/mesh_reader.hpp"

namespace dem::cases {

using core::InputError;
using core::str;
using core::Vec3;

namespace {

core::Wall make_wall(const io::WallConfig& w, const std::vector<core::Material>& materials) {
  core::Wall wall;
  wall.name = w.name;
  wall.material = core::find_material(materials, w.material);
  wall.origin = w.point;
  wall.normal = w.normal;
  wall.velocity = w.velocity;
  wall.active = w.active;
  if (w.type == "plane") {
    wall.kind = core::WallKind::kPlane;
  } else if (w.type == "cylinder") {
    wall.kind = core::WallKind::kCylinder;
    wall.radius = w.radius;
    wall.axial_lo = w.axial_lo;
    wall.axial_hi = w.axial_hi;
    wall.inside = w.inside;
    wall.radial_velocity = w.radial_velocity;
  } else {
    wall.kind = core::WallKind::kMesh;
    io::TriangleSoup soup;
    try {
      soup = io::read_triangle_mesh(w.mesh_file);
    } catch (const InputError& e) {
      throw InputError(str(w.where, ".file: ", e.what()));
    }
    for (auto& tri : soup)
      for (Vec3& v : tri) v *= w.mesh_scale;
    std::shared_ptr<core::TriMesh> mesh;
    try {
      mesh = std::make_shared<core::TriMesh>(core::build_tri_mesh(soup, w.mesh_file));
    } catch (const InputError& e) {
      throw InputError(str(w.where, ".file: ", e.what()));
    }
    if (w.require_closed && !core::is_closed(*mesh))
      throw InputError(str(w.where, ".file: mesh ", w.mesh_file,
                           " is not closed (every edge must join exactly two consistently "
                           "oriented triangles); fix the mesh or set require_closed = false"));
    wall.mesh = std::move(mesh);
    wall.one_sided = w.one_sided;
  }
  wall.mark_rebuild();
  return wall;
}

std::vector<core::SphereSeed> generate(const io::BodyGroupConfig& g, std::vector<Vec3>* velocities) {
  if (g.type == "lattice") {
    core::LatticeSpec spec{g.region, g.inside, g.radius, g.spacing, g.jitter, g.count, g.seed};
    auto out = core::lattice_packing(spec);
    if (out.empty())
      throw InputError(str(g.where, ": the lattice region holds no sphere of radius ", g.radius,
                           " (region smaller than one diameter)"));
    if (g.count > 0 && static_cast<std::int64_t>(out.size()) < g.count)
      throw InputError(str(g.where, ": the lattice region holds only ", out.size(), " of count = ",
                           g.count, " spheres; enlarge the region or reduce the spacing"));
    return out;
  }
  if (g.type == "random") {
    core::RandomPackSpec spec{g.region, g.inside, g.radius_min, g.radius_max, g.count, 0, g.seed};
    auto out = core::random_packing(spec);
    if (static_cast<std::int64_t>(out.size()) < g.count)
      throw InputError(str(g.where, ": random packing placed only ", out.size(), " of count = ",
                           g.count, " non-overlapping spheres in the region; enlarge the region "
                           "or lower count (a random packing reaches a solid fraction of ~0.3)"));
    return out;
  }
  const io::LammpsData data = io::read_lammps_data(g.file);
  if (data.spheres.empty()) throw InputError(str(g.where, ": ", g.file, " holds no atoms"));
  std::vector<core::SphereSeed> out;
  for (const io::SphereRecord& r : data.spheres) {
    if (!(r.diameter > 0.0))
      throw InputError(str(g.file, ": atom ", r.id, " has diameter ", r.diameter, " (must be > 0)"));
    out.push_back({r.x, 0.5 * r.diameter});
    velocities->push_back(r.v);
  }
  return out;
}

// Clumps of a data file's Molecules section: the atoms of one molecule (in Atoms order) are the
// pebbles of one body of the template, in the template's pebble order; the pose is fitted
// (core::fit_rigid), the scale is atom radius / pebble radius, and a fit worse than 1e-3 of the
// pebble radius (data files print ~6 digits) is an input error. Bodies get gids in increasing molecule id; velocity = the
// mean atom velocity.
void add_molecule_clumps(core::State& s, const io::BodyGroupConfig& g, int tmpl, int mat,
                         core::Gid& next_gid) {
  const io::LammpsData data = io::read_lammps_data(g.file);
  std::map<std::int64_t, std::vector<const io::SphereRecord*>> molecules;
  for (const io::SphereRecord& r : data.spheres) {
    if (r.molecule == 0)
      throw InputError(str(g.where, ": ", g.file, ": atom ", r.id, " has no molecule (molecules = \"",
                           g.molecules, "\" needs a Molecules section for every atom)"));
    molecules[r.molecule].push_back(&r);
  }
  const core::ClumpTemplate& t = s.templates[tmpl];
  for (const auto& [mol, atoms] : molecules) {
    if (static_cast<int>(atoms.size()) != t.size())
      throw InputError(str(g.where, ": ", g.file, ": molecule ", mol, " has ", atoms.size(),
                           " atoms, template '", t.name, "' has ", t.size(), " pebbles"));
    const double scale = 0.5 * atoms[0]->diameter / t.pebble_radius[0];
    std::vector<Vec3> points;
    Vec3 v = Vec3::Zero();
    for (std::size_t k = 0; k < atoms.size(); ++k) {
      points.push_back(atoms[k]->x);
      v += atoms[k]->v / static_cast<double>(atoms.size());
      if (std::fabs(0.5 * atoms[k]->diameter - scale * t.pebble_radius[k]) > 1e-6 * scale * t.pebble_radius[k])
        throw InputError(str(g.where, ": ", g.file, ": atom ", atoms[k]->id, " of molecule ", mol,
                             " has diameter ", atoms[k]->diameter, ", template '", t.name,
                             "' pebble ", k, " needs ", 2.0 * scale * t.pebble_radius[k]));
    }
    const core::RigidFit fit = core::fit_rigid(t, scale, points);
    if (fit.residual > 1e-3 * scale * t.pebble_radius[0])
      throw InputError(str(g.where, ": ", g.file, ": molecule ", mol, " is not a rigid copy of template '",
                           t.name, "' (pebble misfit ", fit.residual, " m; atoms must follow the "
                           "template's pebble order)"));
    const core::BodyMass m = core::body_mass(t, s.materials[mat].inertial_density(), scale);
    const std::size_t b = s.bodies.append(next_gid++, fit.x, m.mass, m.inertia, scale, tmpl, mat);
    s.bodies.q[b] = fit.q;
    s.bodies.v[b] = v;
    s.bodies.dof[b] = g.fixed_dofs;
    core::sync_angular_momentum(s.bodies, b);
  }
}

}  // namespace

std::vector<core::Material> stage_materials(const io::CaseConfig& c, const io::StageConfig& s) {
  std::vector<core::Material> materials = c.materials;
  for (const auto& [name, props] : s.material_overrides) {
    core::Material& m = materials[core::find_material(materials, name)];
    for (const auto& [key, value] : props) {
      if (key == "friction") m.friction = value;
      else if (key == "emod") m.emod = value;
      else if (key == "kratio") m.kratio = value;
      else if (key == "damp_normal") m.damp_normal = value;
      else if (key == "damp_shear") m.damp_shear = value;
      else if (key == "local_damping") m.local_damping = value;
      else if (key == "mass_scale") m.mass_scale = value;
    }
  }
  return materials;
}

int template_id(const core::State& s, const std::string& name) {
  for (std::size_t k = 0; k < s.templates.size(); ++k)
    if (s.templates[k].name == name) return static_cast<int>(k);
  throw core::InvariantError(str("no template '", name, "'"));
}

core::ClumpMatch clump_match(const io::ClumpReplacement& r) {
  return r.match == "bounding_radius" ? core::ClumpMatch::bounding_radius : core::ClumpMatch::volume;
}

namespace {

int bond_model_id(const core::State& s, const std::string& name) {
  for (std::size_t k = 0; k < s.bond_models.size(); ++k)
    if (s.bond_models[k].name == name) return static_cast<int>(k);
  throw core::InvariantError(str("no bond model '", name, "'"));
}

// Bonds between the touching pebbles (gap <= tolerance) of different bodies of gids [first, last).
void bond_touching(core::State& s, int model, double gap, core::Gid first, core::Gid last) {
  core::PebbleStore pb;
  s.bodies.n_owned = s.bodies.size();
  core::layout_pebbles(pb, s.bodies, s.templates);
  core::update_pebble_positions(pb, s.bodies, s.templates, 0, s.bodies.size());
  auto in_group = [&](int i) {
    const core::Gid g = s.bodies.gid[pb.body[i]];
    return g >= first && g < last;
  };
  for (const auto& [k1, k2] : core::touching_pebble_pairs(
           pb, gap, [&](int i, int j) { return in_group(i) && in_group(j); }))
    s.bonds.bonds.push_back(core::make_bond(k1, k2, model));
}

}  // namespace

bool wall_active_in_stage(const io::CaseConfig& c, int stage, std::size_t wall) {
  bool active = c.walls[wall].active;
  for (std::size_t k = 0; static_cast<int>(k) <= stage && k < c.stages.size(); ++k)
    if (const auto it = c.stages[k].wall_active.find(c.walls[wall].name); it != c.stages[k].wall_active.end())
      active = it->second;
  return active;
}

namespace {

// Moves the bodies of groups inserted later (and their bonds) out of the state. Bodies are in
// gid order here (gid = index + 1), so a group is the index range [first - 1, last - 1).
std::vector<PendingGroup> hold_back_groups(core::State& s, const io::CaseConfig& c,
                                           const std::vector<std::pair<core::Gid, core::Gid>>& gids) {
  std::vector<PendingGroup> out;
  std::vector<std::size_t> keep;
  std::vector<int> group_of(s.bodies.size(), -1);
  for (std::size_t k = 0; k < c.bodies.size(); ++k) {
    if (c.bodies[k].insert_stage < 0) continue;
    for (core::Gid g = gids[k].first; g < gids[k].second; ++g) group_of[g - 1] = static_cast<int>(out.size());
    out.push_back({c.bodies[k].insert_stage, {}, {}});
  }
  if (out.empty()) return out;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    if (group_of[b] < 0) keep.push_back(b);
    else out[group_of[b]].bodies.append_from(s.bodies, b);
  }
  for (PendingGroup& g : out) g.bodies.n_owned = g.bodies.size();
  s.bodies.permute(keep);
  std::vector<core::Bond> kept;
  for (const core::Bond& bond : s.bonds.bonds) {
    const int p = group_of[(bond.key1 >> 16) - 1];
    const int q = group_of[(bond.key2 >> 16) - 1];
    if (p >= 0 && q >= 0 && p != q)
      throw InputError(str(c.file, ": a bond joins bodies of two groups inserted at different stages"));
    if (p < 0 && q < 0) kept.push_back(bond);
    else out[p >= 0 ? p : q].bonds.push_back(bond);
  }
  s.bonds.bonds = std::move(kept);
  return out;
}

}  // namespace

void insert_group(core::State& s, const PendingGroup& group, bool root) {
  // The histories go through the rebuild as those of migrating bodies do (core::rebuild).
  if (!s.pairs.first.empty()) {
    s.carried_histories = core::save_histories(s.pairs, s.pebbles);
    s.carried_wall_histories = core::save_wall_histories(s.wall_contacts, s.pebbles);
  }
  s.pairs = core::PairList{};
  s.wall_contacts = core::WallContactList{};
  core::BodyStore& bd = s.bodies;
  bd.resize(bd.n_owned);  // ghosts are made again by the rebuild
  if (root)
    for (std::size_t k = 0; k < group.bodies.size(); ++k) bd.append_from(group.bodies, k);
  bd.n_owned = bd.size();
  s.bonds.bonds.insert(s.bonds.bonds.end(), group.bonds.begin(), group.bonds.end());
  core::layout_pebbles(s.pebbles, bd, s.templates);
  core::update_pebble_positions(s.pebbles, bd, s.templates, 0, bd.size());
  s.pebble_x_rebuild.assign(s.pebbles.x.begin(), s.pebbles.x.begin() + s.pebbles.n_owned);
  s.force_rebuild = true;
}

core::State build_state(const io::CaseConfig& c, BuildOutputs* outputs) {
  core::State s;
  for (const io::TemplateConfig& tc : c.templates) {
    TemplateReport report;
    s.templates.push_back(build_template(tc, &report));
    if (outputs) outputs->templates.push_back(report);
  }
  s.materials = c.materials;
  s.pair_overrides = c.pairs;
  s.laws.build(s.materials, s.pair_overrides);
  for (const io::WallConfig& w : c.walls) s.walls.push_back(make_wall(w, s.materials));
  s.bond_models = c.bond_models;
  core::Gid next_gid = 1;
  std::vector<std::pair<core::Gid, core::Gid>> group_gids;  // [first, last) of each [[bodies]]
  for (const io::BodyGroupConfig& g : c.bodies) {
    const int mat = core::find_material(s.materials, g.material);
    const core::Gid first_gid = next_gid;
    if (!g.molecules.empty()) {
      add_molecule_clumps(s, g, template_id(s, g.molecules), mat, next_gid);
      if (!g.bond_model.empty()) bond_touching(s, bond_model_id(s, g.bond_model), g.bond_gap, first_gid, next_gid);
      group_gids.push_back({first_gid, next_gid});
      continue;
    }
    std::vector<Vec3> velocities;
    std::vector<core::SphereSeed> seeds;
    core::GeogridSheet sheet;
    if (g.type == "geogrid") {
      try {
        sheet = core::build_geogrid(g.geogrid);
      } catch (const InputError& e) {
        throw InputError(str(g.where, ": ", e.what()));
      }
      seeds = sheet.spheres;
    } else {
      seeds = generate(g, &velocities);
    }
    const double rho = s.materials[mat].inertial_density();
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      const double r = seeds[k].r;
      const double mass = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      const double inertia = 0.4 * mass * r * r;
      const std::size_t b = s.bodies.append(next_gid++, seeds[k].x, mass, Vec3::Constant(inertia),
                                            r, core::kSphereTemplate, mat);
      s.bodies.v[b] = velocities.empty() ? g.velocity : velocities[k];
      for (int c = 0; c < 3 && g.velocity_spread > 0.0; ++c)
        s.bodies.v[b][c] += g.velocity_spread *
            (2.0 * core::counter_uniform(g.seed, core::kPurposeVelocity, s.bodies.gid[b], c) - 1.0);
      s.bodies.dof[b] = g.fixed_dofs;
    }
    if (!g.clump.template_name.empty()) {
      s.bodies.n_owned = s.bodies.size();
      core::replace_spheres_with_clumps(s, template_id(s, g.clump.template_name),
                                        clump_match(g.clump), g.clump.seed,
                                        s.bodies.size() - seeds.size());
    }
    if (g.type == "geogrid") {  // the members' neighbour pairs (one-pebble bodies: pebble 0)
      const int model = bond_model_id(s, g.bond_model);
      for (const auto& [a, b] : sheet.bonds)
        s.bonds.bonds.push_back(core::make_bond(core::pebble_key(first_gid + a, 0),
                                                core::pebble_key(first_gid + b, 0), model));
    } else if (!g.bond_model.empty()) {
      bond_touching(s, bond_model_id(s, g.bond_model), g.bond_gap, first_gid, next_gid);
    }
    group_gids.push_back({first_gid, next_gid});
  }
  for (const io::ExplicitBonds& eb : c.bonds) {
    const int model = bond_model_id(s, eb.model);
    for (const auto& [ga, pa, gb, pb] : eb.pairs) {
      for (const auto& [g, p] : {std::pair{ga, pa}, std::pair{gb, pb}}) {
        if (g < 1 || g >= next_gid)
          throw InputError(str(eb.where, ": bond pair names body ", g, "; bodies are 1..", next_gid - 1));
        DEM_CHECK(s.bodies.gid[g - 1] == g);  // gids are 1, 2, ... in generation order
        const int pebbles = s.templates[s.bodies.tmpl[g - 1]].size();
        if (p >= pebbles)
          throw InputError(str(eb.where, ": bond pair names pebble ", p, " of body ", g, ", which has ",
                               pebbles, " pebble(s)"));
      }
      if (ga == gb) throw InputError(str(eb.where, ": bond pair joins body ", ga, " to itself"));
      s.bonds.bonds.push_back(core::make_bond(core::pebble_key(ga, static_cast<int>(pa)),
                                              core::pebble_key(gb, static_cast<int>(pb)), model));
    }
  }
  core::sort_unique_bonds(s.bonds.bonds);
  s.bodies.n_owned = s.bodies.size();
  if (outputs) {
    std::vector<Selection>* selections = &outputs->selections;
    for (const io::SelectionConfig& sc : c.selections) {
      Selection sel{sc.name, {}};
      for (std::size_t b = 0; b < s.bodies.size(); ++b) {
        const core::Gid gid = s.bodies.gid[b];
        bool in_groups = sc.of.empty();
        for (std::size_t k = 0; k < c.bodies.size() && !in_groups; ++k)
          for (const std::string& name : sc.of)
            in_groups |= c.bodies[k].name == name && gid >= group_gids[k].first && gid < group_gids[k].second;
        const Vec3& x = s.bodies.x[b];
        const bool inside = !sc.region || ((x.array() >= sc.region->lo.array()).all() &&
                                           (x.array() <= sc.region->hi.array()).all());
        if (in_groups && inside) sel.gids.push_back(gid);
      }
      if (sel.gids.empty())
        throw InputError(str(sc.where, ": selection '", sc.name, "' holds no body (check its region "
                             "and groups)"));
      std::sort(sel.gids.begin(), sel.gids.end());
      selections->push_back(std::move(sel));
    }
  }
  std::vector<PendingGroup> pending = hold_back_groups(s, c, group_gids);
  s.bodies.n_owned = s.bodies.size();
  if (s.bodies.size() == 0 && std::none_of(pending.begin(), pending.end(),
                                           [](const PendingGroup& g) { return g.stage == 0; }))
    throw InputError(str(c.file, ": no body is in the run as the first stage begins (every [[bodies]] "
                         "group has insert_at_stage after it)"));
  if (outputs) {
    outputs->group_gids = group_gids;
    outputs->pending = std::move(pending);
  }
  // Bodies inserted later are the config's care: they enter where the stages have made room.
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    for (const core::Wall& w : s.walls)
      if (w.kind == core::WallKind::kPlane && w.active &&
          (s.bodies.x[b] - w.origin).dot(w.normal) < 0.0)
        throw InputError(str(c.file, ": body ", s.bodies.gid[b], " at (", s.bodies.x[b].transpose(),
                             ") starts behind plane wall '", w.name,
                             "' (walls push along their normal); move the region or the wall"));
  s.gravity = c.gravity;
  s.skin = c.skin;
  s.track_sphere_orientation = c.sphere_orientation;
  s.dt_control.automatic = c.dt_auto;
  s.dt_control.safety = c.dt_safety;
  s.dt_control.fixed_dt = c.dt;
  return s;
}

}  // namespace dem::cases
