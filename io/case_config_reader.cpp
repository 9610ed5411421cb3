#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/body_store.hpp"
#include "io/case_config.hpp"
#include "io/case_config_sections.hpp"
#include "io/toml_reader.hpp"

namespace dem::io {

using core::InputError;
using core::str;
using detail::has_named;
using detail::read_bond_models;
using detail::read_box;
using detail::read_explicit_bonds;
using detail::read_report;
using detail::read_selections;
using detail::wall_index;

namespace detail {

core::BoxRegion read_box(const TomlTable& parent, const std::string& key) {
  const auto t = parent.table(key);
  if (!t) parent.fail(key, "missing region table { lo = [x, y, z], hi = [x, y, z] }");
  core::BoxRegion box{t->vec3("lo"), t->vec3("hi")};
  t->finish();
  for (int d = 0; d < 3; ++d)
    if (!(box.hi[d] > box.lo[d]))
      parent.fail(key, str("empty region: hi[", d, "] = ", box.hi[d], " must exceed lo[", d,
                           "] = ", box.lo[d]));
  return box;
}

int wall_index(const CaseConfig& c, const std::string& name) {
  for (std::size_t w = 0; w < c.walls.size(); ++w)
    if (c.walls[w].name == name) return static_cast<int>(w);
  return -1;
}

}  // namespace detail

namespace {

// --set a.b.c=value: "stages.settle.max_steps=10" selects the [[stages]] entry named settle;
// "stages.0.max_steps=10" the first one.
void apply_override(toml::table& root, const std::string& assignment, OverrideSources& sources) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(str("--set ", assignment, ": expected key=value"));
  const std::string path = assignment.substr(0, eq);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + assignment.substr(eq + 1), std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    throw InputError(str("--set ", assignment, ": the value is not valid TOML (",
                         e.description(), "); strings need quotes, e.g. key='\"text\"'"));
  }
  std::vector<std::string> parts;
  std::stringstream in(path);
  for (std::string p; std::getline(in, p, '.');) parts.push_back(p);
  toml::node* current = &root;
  std::string key_path;  // in the reader's form: stages[1].materials.gravel.friction
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    toml::node* next = nullptr;
    if (toml::table* t = current->as_table()) {
      next = t->get(parts[k]);
      if (!next) next = &t->insert_or_assign(parts[k], toml::table{}).first->second;
      key_path += (key_path.empty() ? "" : ".") + parts[k];
    } else if (toml::array* a = current->as_array()) {
      char* end = nullptr;
      const long index = std::strtol(parts[k].c_str(), &end, 10);
      if (*end == '\0' && index >= 0 && static_cast<std::size_t>(index) < a->size()) {
        next = a->get(index);
        key_path += str("[", index, "]");
      } else {
        for (std::size_t e = 0; e < a->size(); ++e)
          if (toml::table* et = (*a)[e].as_table(); et && et->get("name") &&
                                                    et->get("name")->value_or(std::string()) == parts[k]) {
            next = &(*a)[e];
            key_path += str("[", e, "]");
          }
      }
    }
    if (!next) throw InputError(str("--set ", assignment, ": no entry '", parts[k], "' in '", path, "'"));
    current = next;
  }
  toml::table* target = current->as_table();
  if (!target) throw InputError(str("--set ", assignment, ": '", path, "' does not name a table key"));
  target->insert_or_assign(parts.back(), *parsed.get("v"));
  sources[(key_path.empty() ? "" : key_path + ".") + parts.back()] = assignment;
}

core::Material read_material(const TomlTable& t, bool is_pair) {
  core::Material m;
  if (!is_pair) {
    m.name = t.string("name");
    m.is_wall = t.boolean("wall", false);
    if (!m.is_wall) {
      m.density = t.number("density");
      t.require(m.density > 0.0 && std::isfinite(m.density), "density", "must be > 0 (kg/m^3)");
      m.mass_scale = t.number("mass_scale", 1.0);
      t.require(m.mass_scale >= 1.0 && std::isfinite(m.mass_scale), "mass_scale",
                "must be >= 1 (density scaling of the inertia; gravity keeps the true mass)");
    }
    m.local_damping = t.number("local_damping", 0.0);
    t.require(m.local_damping >= 0.0 && m.local_damping < 1.0, "local_damping", "must be in [0, 1)");
  }
  m.emod = t.number("emod");
  t.require(m.emod > 0.0 && std::isfinite(m.emod), "emod", "must be > 0 (Pa)");
  m.kratio = t.number("kratio", 1.0);
  t.require(m.kratio > 0.0 && std::isfinite(m.kratio), "kratio", "must be > 0");
  m.friction = t.number("friction", 0.0);
  t.require(m.friction >= 0.0 && std::isfinite(m.friction), "friction", "must be >= 0");
  m.damp_normal = t.number("damp_normal", 0.0);
  t.require(m.damp_normal >= 0.0 && m.damp_normal <= 1.0, "damp_normal", "must be in [0, 1]");
  m.damp_shear = t.number("damp_shear", 0.0);
  t.require(m.damp_shear >= 0.0 && m.damp_shear <= 1.0, "damp_shear", "must be in [0, 1]");
  m.dashpot_mode = static_cast<int>(t.integer("dashpot_mode", 0));
  t.require(m.dashpot_mode >= 0 && m.dashpot_mode <= 3, "dashpot_mode", "must be 0, 1, 2 or 3");
  const std::string mode = t.string("normal_force", "absolute");
  t.require(mode == "absolute" || mode == "incremental", "normal_force",
            "must be \"absolute\" or \"incremental\"");
  m.normal_mode = mode == "absolute" ? core::NormalForceMode::kAbsolute
                                     : core::NormalForceMode::kIncremental;
  return m;
}


std::uint8_t read_fixed(const TomlTable& t) {
  if (!t.has("fix")) return 0;
  std::uint8_t bits = 0;
  for (const std::string& s : t.strings("fix")) {
    static const char* names[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
    bool known = false;
    for (int k = 0; k < 6; ++k)
      if (s == names[k]) bits |= static_cast<std::uint8_t>(1u << k), known = true;
    if (s == "all") bits = core::kFixAll, known = true;
    if (!known) t.fail("fix", str("unknown degree of freedom '", s, "'; allowed: vx vy vz wx wy wz all"));
  }
  return bits;
}

std::string resolve_relative(const std::string& config_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(config_file).parent_path() / p).lexically_normal().string();
}

void read_walls(const TomlTable& root, CaseConfig& c);
void require_contact_pairs(const CaseConfig& c);
void read_templates(const TomlTable& root, CaseConfig& c);
ClumpReplacement read_replacement(const TomlTable& t, const std::string& key, const CaseConfig& c);
void read_bodies(const TomlTable& root, CaseConfig& c);
void read_stages(const TomlTable& root, CaseConfig& c);
void resolve_insert_stages(CaseConfig& c);

}  // namespace

namespace {

// FNV-1a (64 bit) of the config as toml++ writes it back, [output] left out: what a checkpoint's
// restart must agree with (outputs may change between jobs, the physics may not).
std::string physics_hash(const toml::table& root) {
  toml::table copy = root;
  copy.erase("output");
  std::ostringstream text;
  text << copy;
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char ch : text.str()) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace

CaseConfig read_case_config(const std::string& path, const std::vector<std::string>& overrides) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(str(path, ": cannot open the case file (no such file)"));
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(str(path, ":", e.source().begin.line, ":", e.source().begin.column,
                         ": not valid TOML: ", e.description()));
  }
  auto sources = std::make_shared<OverrideSources>();
  for (const std::string& o : overrides) apply_override(root, o, *sources);
  CaseConfig c;
  c.file = path;
  c.config_hash = physics_hash(root);
  const TomlTable top(root, path, "", sources);
  if (auto t = top.table("case")) {
    c.name = t->string("name", std::filesystem::path(path).stem().string());
    const std::int64_t seed = t->integer("seed", 1);
    t->require(seed >= 0, "seed", "must be >= 0");
    c.seed = static_cast<std::uint64_t>(seed);
    t->finish();
  } else {
    c.name = std::filesystem::path(path).stem().string();
  }
  const auto num = top.table("numerics");
  if (!num) throw InputError(str(path, ": missing table [numerics] (skin, dt, gravity)"));
  std::string dt_text;
  if (!num->has("dt")) {
    c.dt_auto = true;
  } else if (auto dt = num->number_or_string("dt", &dt_text)) {
    c.dt_auto = false;
    c.dt_where = num->location_of("dt");
    c.dt = *dt;
    num->require(c.dt > 0.0 && std::isfinite(c.dt), "dt", "must be > 0 (s) or \"auto\"");
  } else {
    num->require(dt_text == "auto", "dt", "must be a number of seconds or \"auto\"");
  }
  c.dt_safety = num->number("dt_safety", 0.5);
  num->require(c.dt_safety > 0.0 && c.dt_safety <= 1.0, "dt_safety", "must be in (0, 1]");
  c.allow_dt_above_critical = num->boolean("allow_dt_above_critical", false);
  c.skin = num->number("skin");
  num->require(c.skin > 0.0 && std::isfinite(c.skin), "skin", "must be > 0 (m)");
  c.gravity = num->vec3("gravity", c.gravity);
  c.sphere_orientation = num->boolean("sphere_orientation", true);
  num->finish();

  for (const TomlTable& t : top.array_of_tables("materials")) {
    core::Material m = read_material(t, false);
    if (core::find_material(c.materials, m.name) >= 0)
      t.fail("name", "a material of this name is already defined");
    t.finish();
    c.materials.push_back(m);
  }
  if (c.materials.empty()) throw InputError(str(path, ": no [[materials]] defined"));
  for (const TomlTable& t : top.array_of_tables("contact_pairs")) {
    const auto names = t.strings("materials");
    if (names.size() != 2) t.fail("materials", "expected two material names");
    for (const auto& n : names)
      if (core::find_material(c.materials, n) < 0) t.fail("materials", str("unknown material '", n, "'"));
    c.pairs.push_back({names[0], names[1], read_material(t, true)});
    t.finish();
  }
  read_walls(top, c);
  read_templates(top, c);
  read_bond_models(top, c);
  read_bodies(top, c);
  require_contact_pairs(c);
  read_explicit_bonds(top, c);
  read_selections(top, c);
  read_stages(top, c);
  resolve_insert_stages(c);
  read_report(top, c);
  if (auto t = top.table("output")) {
    c.output.series_interval = t->integer("series_interval", 100);
    t->require(c.output.series_interval >= 1, "series_interval", "must be >= 1 (steps)");
    c.output.snapshot_interval = t->integer("snapshot_interval", 0);
    t->require(c.output.snapshot_interval >= 0, "snapshot_interval", "must be >= 0 (0: final only)");
    c.output.progress_seconds = t->number("progress_seconds", 5.0);
    t->require(c.output.progress_seconds > 0.0, "progress_seconds", "must be > 0");
    c.output.snapshots = t->boolean("snapshots", true);
    c.output.checkpoint_interval = t->integer("checkpoint_interval", 0);
    t->require(c.output.checkpoint_interval >= 0, "checkpoint_interval", "must be >= 0 (steps; 0: off)");
    c.output.checkpoint_seconds = t->number("checkpoint_seconds", 0.0);
    t->require(c.output.checkpoint_seconds >= 0.0, "checkpoint_seconds",
               "must be >= 0 (wall seconds; 0: off)");
    c.output.checkpoint_at_stage_end = t->boolean("checkpoint_at_stage_end", true);
    c.output.checkpoint_keep = t->integer("checkpoint_keep", 2);
    t->require(c.output.checkpoint_keep >= 1, "checkpoint_keep", "must be >= 1");
    t->finish();
  }
  if (auto t = top.table("decomposition")) {
    c.decomposition.method = t->string("method", "metis");
    t->require(c.decomposition.method == "metis" || c.decomposition.method == "slabs" ||
                   c.decomposition.method == "bricks",
               "method", "must be \"metis\", \"slabs\" or \"bricks\"");
    const std::string axis = t->string("slab_axis", "z");
    t->require(axis == "x" || axis == "y" || axis == "z", "slab_axis", "must be \"x\", \"y\" or \"z\"");
    c.decomposition.slab_axis = axis[0] - 'x';
    c.decomposition.balance = t->string("balance", "work");
    t->require(c.decomposition.balance == "work" || c.decomposition.balance == "pebbles", "balance",
               "must be \"work\" (bodies, pebbles, pairs and bonds at their costs) or \"pebbles\"");
    core::WorkModel& cost = c.decomposition.cost;
    for (auto [key, value] : {std::pair{"cost_body", &cost.body}, {"cost_pebble", &cost.pebble},
                              {"cost_pair", &cost.pair}, {"cost_bond", &cost.bond}}) {
      *value = t->integer(key, *value);
      t->require(*value >= 0 && *value <= 1'000'000, key,
                 "must be an integer cost per item and step, 0 to 1000000 (about ns)");
    }
    t->require(cost.body + cost.pebble + cost.pair + cost.bond > 0, "cost_body",
               "the costs cost_body, cost_pebble, cost_pair and cost_bond must not all be 0");
    if (c.decomposition.balance == "pebbles") cost = core::WorkModel::pebbles_only();
    c.decomposition.rebalance_threshold = t->number("rebalance_threshold", 1.2);
    t->require(c.decomposition.rebalance_threshold == 0.0 || c.decomposition.rebalance_threshold > 1.0,
               "rebalance_threshold", "must be > 1 (max/mean work per rank), or 0 to never rebalance");
    c.decomposition.time_rebalance_threshold = t->number("time_rebalance_threshold", 0.0);
    t->require(c.decomposition.time_rebalance_threshold == 0.0 ||
                   c.decomposition.time_rebalance_threshold > 1.0,
               "time_rebalance_threshold",
               "must be > 1 (max/mean work seconds per rank), or 0 to never rebalance on time");
    c.decomposition.time_rebalance_window = t->number("time_rebalance_window", 1.0);
    t->require(c.decomposition.time_rebalance_window > 0.0, "time_rebalance_window",
               "must be > 0 (work seconds a measurement spans)");
    t->finish();
  }
  top.finish();
  return c;
}

namespace {

void read_walls(const TomlTable& top, CaseConfig& c) {
  for (const TomlTable& t : top.array_of_tables("walls")) {
    WallConfig w;
    w.where = t.location() + ": " + t.path();
    w.name = t.string("name");
    if (has_named(c.walls, w.name)) t.fail("name", "a wall of this name is already defined");
    w.type = t.string("type");
    w.material = t.string("material");
    const int mat = core::find_material(c.materials, w.material);
    t.require(mat >= 0, "material", "names no [[materials]] entry");
    t.require(c.materials[mat].is_wall, "material", "must be a wall material (wall = true)");
    w.velocity = t.vec3("velocity", core::Vec3::Zero());
    w.active = t.boolean("active", true);
    if (w.type == "plane") {
      w.point = t.vec3("point");
      w.normal = t.vec3("normal");
      t.require(w.normal.norm() > 0.0, "normal", "must be a non-zero vector");
      w.normal.normalize();
    } else if (w.type == "cylinder") {
      w.point = t.vec3("axis_point");
      w.normal = t.vec3("axis");
      t.require(w.normal.norm() > 0.0, "axis", "must be a non-zero vector");
      w.normal.normalize();
      w.radius = t.number("radius");
      t.require(w.radius > 0.0, "radius", "must be > 0 (m)");
      w.inside = t.string("side", "inside") == "inside";
      t.require(t.string("side", "inside") == "inside" || t.string("side", "inside") == "outside",
                "side", "must be \"inside\" or \"outside\"");
      if (t.has("axial_range")) {
        const auto r = t.numbers("axial_range", 2);
        t.require(r[1] > r[0], "axial_range", "must be [lo, hi] with hi > lo (m along the axis)");
        w.axial_lo = r[0], w.axial_hi = r[1];
      }
      w.radial_velocity = t.number("radial_velocity", 0.0);
    } else if (w.type == "mesh") {
      w.mesh_file = resolve_relative(c.file, t.string("file"));
      w.mesh_scale = t.number("scale", 1.0);
      t.require(w.mesh_scale > 0.0, "scale", "must be > 0 (mesh units to metres)");
      w.point = t.vec3("translate", core::Vec3::Zero());
      w.require_closed = t.boolean("require_closed", false);
      w.one_sided = t.boolean("one_sided", false);
    } else {
      t.fail("type", "must be \"plane\", \"cylinder\" or \"mesh\"");
    }
    t.finish();
    c.walls.push_back(w);
  }
}

// Two different solid materials in contact need an explicit law (core/material.hpp).
void require_contact_pairs(const CaseConfig& c) {
  for (std::size_t a = 0; a < c.bodies.size(); ++a)
    for (std::size_t b = a + 1; b < c.bodies.size(); ++b) {
      const std::string& ma = c.bodies[a].material;
      const std::string& mb = c.bodies[b].material;
      if (ma == mb) continue;
      bool found = false;
      for (const core::PairOverride& p : c.pairs)
        found |= (p.a == ma && p.b == mb) || (p.a == mb && p.b == ma);
      if (!found)
        throw InputError(str(c.bodies[b].where, ": material '", mb, "' meets material '", ma,
                             "' of ", c.bodies[a].where, " but no [[contact_pairs]] entry with "
                             "materials = [\"", ma, "\", \"", mb, "\"] gives their contact law"));
    }
}

void read_templates(const TomlTable& top, CaseConfig& c) {
  for (const TomlTable& t : top.array_of_tables("templates")) {
    TemplateConfig m;
    m.where = t.location() + ": " + t.path();
    m.name = t.string("name");
    t.require(m.name != "sphere", "name", "\"sphere\" is the built-in one-pebble template");
    if (has_named(c.templates, m.name)) t.fail("name", "a template of this name is already defined");
    m.source = t.string("source", "angular");  // the default crushed-limestone shape
    if (m.source == "pebbles") {
      for (const auto& row : t.number_rows("pebbles", 4)) {
        m.pebble_pos.emplace_back(row[0], row[1], row[2]);
        m.pebble_radius.push_back(row[3]);
        t.require(std::isfinite(row[0]) && std::isfinite(row[1]) && std::isfinite(row[2]) &&
                      row[3] > 0.0 && std::isfinite(row[3]),
                  "pebbles", "rows must be [x, y, z, radius] with radius > 0");
      }
    } else if (m.source == "mesh" || m.source == "angular") {
      if (m.source == "mesh") {
        m.mesh_file = resolve_relative(c.file, t.string("file"));
        m.mesh_scale = t.number("scale", 1.0);
        t.require(m.mesh_scale > 0.0, "scale", "must be > 0 (mesh units to template units)");
      } else {
        m.elongation = t.number("elongation", m.elongation);
        t.require(m.elongation >= 1.0 && m.elongation <= 5.0, "elongation", "must be in [1, 5] (L / I)");
        m.flatness = t.number("flatness", m.flatness);
        t.require(m.flatness >= 1.0 && m.flatness <= 5.0, "flatness", "must be in [1, 5] (I / S)");
        m.facets = static_cast<int>(t.integer("facets", m.facets));
        t.require(m.facets >= 0 && m.facets <= 200, "facets", "must be in [0, 200] (cut planes)");
        m.cut_depth = t.number("cut_depth", m.cut_depth);
        t.require(m.cut_depth >= 0.0 && m.cut_depth < 1.0, "cut_depth", "must be in [0, 1)");
        m.subdivisions = static_cast<int>(t.integer("subdivisions", m.subdivisions));
        t.require(m.subdivisions >= 1 && m.subdivisions <= 5, "subdivisions", "must be in [1, 5]");
        const std::int64_t seed = t.integer("shape_seed", 1);
        t.require(seed >= 0, "shape_seed", "must be >= 0");
        m.shape_seed = static_cast<std::uint64_t>(seed);
      }
      m.distance_deg = t.number("distance", m.distance_deg);
      t.require(m.distance_deg > 0.0 && m.distance_deg < 180.0, "distance", "must be in (0, 180) degrees");
      m.ratio = t.number("ratio", m.ratio);
      t.require(m.ratio > 0.0 && m.ratio < 1.0, "ratio", "must be in (0, 1) (r_min / r_max)");
      m.max_pebbles = static_cast<int>(t.integer("max_pebbles", 0));
      t.require(m.max_pebbles >= 0 && m.max_pebbles < 60000, "max_pebbles", "must be in [0, 60000) (0: no cap)");
    } else {
      t.fail("source", "must be \"pebbles\", \"mesh\" or \"angular\"");
    }
    m.mass_from = t.string("mass_from", m.source == "pebbles" ? "pebbles" : "mesh");
    t.require(m.mass_from == "pebbles" || m.mass_from == "given" ||
                  (m.mass_from == "mesh" && m.source != "pebbles"),
              "mass_from", m.source == "pebbles" ? "must be \"pebbles\" or \"given\" (no mesh)"
                                                 : "must be \"mesh\", \"pebbles\" or \"given\"");
    if (m.mass_from == "given") {  // PFC's user-given V and I (MODELS.md c.1, option 3)
      m.given_volume = t.number("volume");
      t.require(m.given_volume > 0.0 && std::isfinite(m.given_volume), "volume",
                "must be > 0 (template units^3)");
      m.given_inertia = t.vec3("inertia");
      t.require(m.given_inertia.minCoeff() > 0.0, "inertia",
                "must be three principal moments > 0 for unit density (template units^5)");
    }
    m.density_scaling = t.boolean("density_scaling", false);
    t.require(!m.density_scaling || (m.mass_from == "pebbles" && m.source != "pebbles"),
              "density_scaling", "needs mass_from = \"pebbles\" and a mesh to scale to");
    t.finish();
    c.templates.push_back(m);
  }
}

// key = { template = "name", match = "volume" | "bounding_radius", seed = 1 }
ClumpReplacement read_replacement(const TomlTable& parent, const std::string& key,
                                  const CaseConfig& c) {
  ClumpReplacement r;
  const auto t = parent.table(key);
  if (!t) parent.fail(key, "expected a table { template = \"name\", match = \"volume\" }");
  r.template_name = t->string("template");
  t->require(has_named(c.templates, r.template_name), "template", "names no [[templates]] entry");
  r.match = t->string("match", "volume");
  t->require(r.match == "volume" || r.match == "bounding_radius", "match",
             "must be \"volume\" (equal volume) or \"bounding_radius\" (radius = bounding radius)");
  const std::int64_t seed = t->integer("seed", static_cast<std::int64_t>(c.seed));
  t->require(seed >= 0, "seed", "must be >= 0");
  r.seed = static_cast<std::uint64_t>(seed);
  if (key == "replace_spheres" && t->has("of")) {
    r.of = t->strings("of");
    for (const std::string& name : r.of)
      t->require(has_named(c.bodies, name), "of", str("names no [[bodies]] group '", name, "'"));
  }
  t->finish();
  return r;
}

void read_bodies(const TomlTable& top, CaseConfig& c) {
  for (const TomlTable& t : top.array_of_tables("bodies")) {
    BodyGroupConfig g;
    g.where = t.location() + ": " + t.path();
    g.type = t.string("type");
    g.name = t.string("name", "");
    if (!g.name.empty() && has_named(c.bodies, g.name)) t.fail("name", "a [[bodies]] group of this name is already defined");
    g.material = t.string("material");
    const int mat = core::find_material(c.materials, g.material);
    t.require(mat >= 0, "material", "names no [[materials]] entry");
    t.require(!c.materials[mat].is_wall, "material", "is a wall material; bodies need a solid one");
    const std::int64_t seed = t.integer("seed", static_cast<std::int64_t>(c.seed));
    t.require(seed >= 0, "seed", "must be >= 0");
    g.seed = static_cast<std::uint64_t>(seed);
    g.velocity = t.vec3("velocity", core::Vec3::Zero());
    g.velocity_spread = t.number("velocity_spread", 0.0);
    t.require(g.velocity_spread >= 0.0 && std::isfinite(g.velocity_spread), "velocity_spread",
              "must be >= 0 (m/s)");
    g.fixed_dofs = read_fixed(t);
    if (t.has("clump")) g.clump = read_replacement(t, "clump", c);
    g.insert_stage_name = t.string("insert_at_stage", "");
    if (t.has("insert_at_stage"))
      t.require(g.type != "file", "insert_at_stage", "is for generated groups (lattice, random, geogrid)");
    if (g.type == "lattice" || g.type == "random") {
      g.region = read_box(t, "region");
      if (t.has("inside_wall")) {
        const std::string name = t.string("inside_wall");
        const auto it = std::find_if(c.walls.begin(), c.walls.end(),
                                     [&](const WallConfig& w) { return w.name == name; });
        t.require(it != c.walls.end(), "inside_wall", "names no [[walls]] entry");
        t.require(it->type == "cylinder" && it->inside, "inside_wall",
                  str("must name a cylinder wall with side = \"inside\" ('", name, "' is not one)"));
        g.inside = {it->point, it->normal, it->radius};
      }
      if (g.type == "lattice") {
        g.radius = t.number("radius");
        t.require(g.radius > 0.0 && std::isfinite(g.radius), "radius", "must be > 0 (m)");
        g.spacing = t.number("spacing", 2.0 * g.radius);
        t.require(g.spacing >= 2.0 * g.radius, "spacing", "must be >= 2 * radius (no overlap)");
        g.jitter = t.number("jitter", 0.0);
        t.require(g.jitter >= 0.0 && 2.0 * g.jitter < g.spacing - 2.0 * g.radius + 1e-300,
                  "jitter", "must be >= 0 and < (spacing - 2 radius) / 2 (no overlap)");
        g.count = t.integer("count", -1);
        t.require(g.count == -1 || g.count >= 1, "count", "must be >= 1 (or absent: fill the region)");
      } else {
        if (t.has("radius_range")) {
          const auto r = t.numbers("radius_range", 2);
          g.radius_min = r[0], g.radius_max = r[1];
          t.require(r[0] > 0.0 && r[1] >= r[0], "radius_range", "must be [min, max] with 0 < min <= max (m)");
        } else {
          g.radius_min = g.radius_max = t.number("radius");
          t.require(g.radius_min > 0.0 && std::isfinite(g.radius_min), "radius", "must be > 0 (m)");
        }
        g.count = t.integer("count");
        t.require(g.count >= 1, "count", "must be >= 1");
      }
    } else if (g.type == "file") {
      g.file = resolve_relative(c.file, t.string("file"));
      if (t.has("molecules")) {
        g.molecules = t.string("molecules");
        t.require(has_named(c.templates, g.molecules), "molecules", "names no [[templates]] entry");
        t.require(!t.has("clump"), "clump", "cannot be combined with molecules (already clumps)");
      }
    } else if (g.type == "geogrid") {
      core::GeogridSpec& grid = g.geogrid;
      grid.region = read_box(t, "region");
      grid.height = t.number("height");
      grid.radius = t.number("radius", grid.radius);
      // Default: the first junction's particles just inside the region's low corner.
      grid.origin = t.vec3("origin", grid.region.lo + core::Vec3(grid.radius, grid.radius, 0.0));
      grid.aperture_md = t.number("aperture_md", grid.aperture_md);
      grid.aperture_xmd = t.number("aperture_xmd", grid.aperture_xmd);
      grid.rib_particles = static_cast<int>(t.integer("rib_particles", grid.rib_particles));
      grid.bar_particles = static_cast<int>(t.integer("bar_particles", grid.bar_particles));
      const std::string md = t.string("md_axis", "x");
      t.require(md == "x" || md == "y", "md_axis", "must be \"x\" or \"y\" (the machine direction)");
      grid.md_axis = md == "x" ? 0 : 1;
      if (!t.has("bond_model"))
        t.fail("bond_model", "is required for a geogrid (names a [[bond_models]] entry)");
    } else {
      t.fail("type", "must be \"lattice\", \"random\", \"file\" or \"geogrid\"");
    }
    if (t.has("bond_model")) {
      g.bond_model = t.string("bond_model");
      t.require(has_named(c.bond_models, g.bond_model), "bond_model", "names no [[bond_models]] entry");
      if (g.type != "geogrid") {
        g.bond_gap = t.number("bond_gap", 0.0);
        t.require(g.bond_gap >= 0.0 && std::isfinite(g.bond_gap), "bond_gap",
                  "must be >= 0 (m): pebbles of the group whose gap is at most this are bonded");
      }
    }
    t.finish();
    c.bodies.push_back(g);
  }
  if (c.bodies.empty()) throw InputError(str(c.file, ": no [[bodies]] defined"));
}


// [stages.walls.NAME.servo] (MODELS.md d.1): target stress, gain, speed cap and loaded area.
core::WallServo read_servo(const TomlTable& t, const CaseConfig& c, const std::string& wall) {
  const WallConfig& w = c.walls[wall_index(c, wall)];
  core::WallServo s;
  s.active = true;
  s.target_stress = 1e3 * t.number("stress_kPa");
  t.require(s.target_stress > 0.0, "stress_kPa", "must be > 0 (compression)");
  if (w.type == "mesh") {
    if (!t.has("push_direction"))
      t.fail("push_direction", "is required for a mesh wall: the direction into the sample");
    s.push_direction = t.vec3("push_direction");
    t.require(s.push_direction.norm() > 0.0, "push_direction", "must be a non-zero vector");
    s.push_direction.normalize();
  }
  s.gain_factor = t.number("gain", 0.5);
  t.require(s.gain_factor > 0.0 && s.gain_factor <= 1.0, "gain", "must be in (0, 1] (alpha)");
  s.max_velocity = t.number("max_velocity");
  t.require(s.max_velocity > 0.0, "max_velocity", "must be > 0 (m/s)");
  int sources = 0;
  if (t.has("area")) {
    s.area = t.number("area");
    t.require(s.area > 0.0, "area", "must be > 0 (m^2)");
    ++sources;
  }
  if (t.has("area_of_cylinder")) {
    const std::string other = t.string("area_of_cylinder");
    s.area_of_cylinder = wall_index(c, other);
    t.require(w.type == "plane" && s.area_of_cylinder >= 0 &&
                  c.walls[s.area_of_cylinder].type == "cylinder",
              "area_of_cylinder", "must name a cylinder wall, for a plane servo (A = pi R^2)");
    ++sources;
  }
  if (t.has("height_between")) {
    const auto names = t.strings("height_between");
    const bool two = names.size() == 2;
    s.height_lo = two ? wall_index(c, names[0]) : -1;
    s.height_hi = two ? wall_index(c, names[1]) : -1;
    t.require(w.type == "cylinder" && s.height_lo >= 0 && s.height_hi >= 0 &&
                  c.walls[s.height_lo].type == "plane" && c.walls[s.height_hi].type == "plane",
              "height_between",
              "must name two plane walls, for a cylinder servo (A = 2 pi R H)");
    ++sources;
  }
  if (sources != 1)
    t.fail("stress_kPa", "give the loaded area once: area (m^2), area_of_cylinder (a plane) or "
                         "height_between (a cylinder)");
  if (t.has("shrink_with")) {
    const std::string other = t.string("shrink_with");
    s.shrink_wall = wall_index(c, other);
    t.require(s.shrink_wall >= 0 && s.area > 0.0, "shrink_with",
              "must name a wall, with a fixed area (a shear box: A = area - shrink_length * slide)");
    s.shrink_origin0 = c.walls[s.shrink_wall].point;
    s.shrink_length = t.number("shrink_length");
    t.require(s.shrink_length > 0.0, "shrink_length", "must be > 0 (m): the box length L across the slide");
  }
  t.finish();
  return s;
}

void read_stages(const TomlTable& top, CaseConfig& c) {
  for (const TomlTable& t : top.array_of_tables("stages")) {
    StageConfig s;
    s.name = t.string("name");
    if (has_named(c.stages, s.name)) t.fail("name", "a stage of this name is already defined (names must be unique)");
    s.max_steps = t.integer("max_steps", -1);
    t.require(s.max_steps == -1 || s.max_steps >= 1, "max_steps", "must be >= 1");
    s.max_time = t.number("max_time", -1.0);
    t.require(s.max_time == -1.0 || s.max_time > 0.0, "max_time", "must be > 0 (s)");
    s.stop_ratio = t.number("stop_ratio", -1.0);
    t.require(s.stop_ratio == -1.0 || (s.stop_ratio > 0.0 && s.stop_ratio < 1.0), "stop_ratio",
              "must be in (0, 1) (unbalanced-force ratio, e.g. 1e-5)");
    s.stop_speed = t.number("stop_speed", -1.0);
    t.require(s.stop_speed == -1.0 || s.stop_speed > 0.0, "stop_speed",
              "must be > 0 (m/s, rms speed of the free bodies)");
    if (s.max_steps < 0 && s.max_time < 0.0)
      t.fail("name", "a stage needs max_steps or max_time (a bound, also with stop_ratio or stop_speed)");
    s.min_steps = t.integer("min_steps", 0);
    t.require(s.min_steps >= 0, "min_steps", "must be >= 0");
    s.min_time = t.number("min_time", 0.0);
    t.require(s.min_time >= 0.0 && std::isfinite(s.min_time), "min_time", "must be >= 0 (s)");
    s.check_interval = t.integer("check_interval", 10);
    t.require(s.check_interval >= 1, "check_interval", "must be >= 1 (steps)");
    if (t.has("local_damping")) {
      s.local_damping = t.number("local_damping");
      t.require(*s.local_damping >= 0.0 && *s.local_damping < 1.0, "local_damping", "must be in [0, 1)");
    }
    if (t.has("gravity")) s.gravity = t.vec3("gravity");
    s.timed = t.boolean("timed", false);
    s.quench = t.boolean("quench", false);
    if (t.has("end_run_on")) {
      s.end_run_on = t.strings("end_run_on");
      static const std::vector<std::string> reasons{"stop_ratio",     "stop_speed",       "stop_wall_stress",
                                                    "stop_wall_rest", "stop_wall_travel", "max_steps", "max_time"};
      std::string all;
      for (const std::string& r : reasons) all += (all.empty() ? "" : " ") + r;
      for (const std::string& r : s.end_run_on)
        t.require(std::find(reasons.begin(), reasons.end(), r) != reasons.end(), "end_run_on",
                  str("'", r, "' is not an end reason (", all, ")"));
    }
    if (t.has("replace_spheres")) s.replace = read_replacement(t, "replace_spheres", c);
    if (auto mats = t.table("materials")) {
      for (const std::string& name : mats->keys()) {
        if (core::find_material(c.materials, name) < 0) mats->fail(name, "names no [[materials]] entry");
        const auto props = mats->table(name);
        if (!props) mats->fail(name, "expected a table of material properties");
        for (const std::string& key : props->keys()) {
          static const char* allowed[] = {"friction", "emod", "kratio", "damp_normal", "damp_shear", "local_damping", "mass_scale"};
          bool ok = false;
          std::string all;
          for (const char* a : allowed) {
            ok |= key == a;
            all += str(all.empty() ? "" : " ", a);
          }
          if (!ok) props->fail(key, "can not be changed by a stage; allowed: " + all);
          const double v = props->number(key);
          s.material_overrides[name][key] = v;
          if (key == "friction") props->require(v >= 0.0, key, "must be >= 0");
          if (key == "emod" || key == "kratio") props->require(v > 0.0, key, "must be > 0");
          if (key == "damp_normal" || key == "damp_shear") props->require(v >= 0.0 && v <= 1.0, key, "must be in [0, 1]");
          if (key == "local_damping") props->require(v >= 0.0 && v < 1.0, key, "must be in [0, 1)");
          if (key == "mass_scale") {
            props->require(v >= 1.0 && std::isfinite(v), key, "must be >= 1");
            props->require(!c.materials[core::find_material(c.materials, name)].is_wall, key,
                           "applies to solid materials, not to a wall material");
          }
        }
      }
    }
    if (auto sel = t.table("selections")) {
      for (const std::string& name : sel->keys()) {
        if (!has_named(c.selections, name)) sel->fail(name, "names no [[selections]] entry");
        const auto props = sel->table(name);
        if (!props) sel->fail(name, "expected a table { fix = [...], velocity = [vx, vy, vz] }");
        SelectionAction a;
        a.fixed_dofs = read_fixed(*props);
        a.velocity = props->vec3("velocity", a.velocity);
        a.spin = props->vec3("spin", a.spin);
        props->finish();
        s.selection_actions[name] = a;
      }
    }
    if (auto walls = t.table("walls")) {
      for (const std::string& name : walls->keys()) {
        if (!has_named(c.walls, name)) walls->fail(name, "names no [[walls]] entry");
        const auto props = walls->table(name);
        if (!props)
          walls->fail(name, "expected a table { velocity = [vx, vy, vz] } or { servo = {...} }");
        if (props->has("active")) s.wall_active[name] = props->boolean("active", true);
        if (props->has("place_above")) {
          const double gap = props->number("place_above");
          props->require(gap >= 0.0, "place_above", "must be >= 0 (m): the gap left above the bodies");
          const int w = wall_index(c, name);
          props->require(c.walls[w].type == "mesh", "place_above",
                         "applies to a mesh wall (it is set down on the bodies under its plan)");
          s.wall_place_above[name] = gap;
        }
        if (auto servo = props->table("servo")) {
          if (props->has("velocity")) props->fail("velocity", "a servo-controlled wall has no set velocity");
          s.wall_servos[name] = read_servo(*servo, c, name);
        } else if (props->has("velocity") || !(props->has("active") || props->has("place_above"))) {
          s.wall_velocities[name] = props->vec3("velocity");
          if (props->has("ramp_time")) {
            const double ramp = props->number("ramp_time");
            props->require(ramp > 0.0, "ramp_time", "must be > 0 (s): the velocity rises smoothly over it");
            s.wall_ramps[name] = ramp;
          }
        }
        props->finish();
      }
    }
    // The wall a stop condition watches.
    auto stop_wall = [&](const TomlTable& stop) {
      const int w = wall_index(c, stop.string("wall"));
      stop.require(w >= 0, "wall", "names no [[walls]] entry");
      return w;
    };
    if (auto stop = t.table("stop_wall_stress")) {
      s.stop_wall = stop_wall(*stop);
      s.stop_stress = 1e3 * stop->number("stress_kPa");
      stop->require(s.stop_stress > 0.0, "stress_kPa", "must be > 0 (compression on the wall)");
      s.stop_area = stop->number("area");
      stop->require(s.stop_area > 0.0, "area", "must be > 0 (m^2): the loaded area");
      stop->finish();
    }
    if (auto stop = t.table("stop_wall_rest")) {
      s.rest_wall = stop_wall(*stop);
      s.rest_distance = stop->number("distance");
      stop->require(s.rest_distance > 0.0, "distance", "must be > 0 (m): the most the wall may move in a window at rest");
      s.rest_time = stop->number("time");
      stop->require(s.rest_time > 0.0, "time", "must be > 0 (s): the window");
      stop->finish();
    }
    if (auto stop = t.table("stop_wall_travel")) {
      s.stop_travel_wall = stop_wall(*stop);
      s.stop_travel = stop->number("distance");
      stop->require(s.stop_travel > 0.0, "distance", "must be > 0 (m): the wall's travel since the stage began");
      if (stop->has("since")) {
        const std::string since = stop->string("since");
        for (std::size_t k = 0; k < c.stages.size(); ++k)
          if (c.stages[k].name == since) s.stop_travel_since = static_cast<int>(k);
        if (since == s.name) s.stop_travel_since = static_cast<int>(c.stages.size());
        stop->require(s.stop_travel_since >= 0, "since", "names no earlier [[stages]] entry (or this one)");
      }
      stop->finish();
    }
    t.finish();
    c.stages.push_back(s);
  }
  if (c.stages.empty()) throw InputError(str(c.file, ": no [[stages]] defined"));
}

// [[bodies]] insert_at_stage names a stage, known only once the stages are read.
void resolve_insert_stages(CaseConfig& c) {
  for (BodyGroupConfig& g : c.bodies) {
    if (g.insert_stage_name.empty()) continue;
    for (std::size_t k = 0; k < c.stages.size(); ++k)
      if (c.stages[k].name == g.insert_stage_name) g.insert_stage = static_cast<int>(k);
    if (g.insert_stage < 0)
      throw InputError(str(g.where, ": key 'insert_at_stage' = \"", g.insert_stage_name,
                           "\": names no [[stages]] entry"));
  }
}

}  // namespace
}  // namespace dem::io
