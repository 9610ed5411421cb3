// [report] of a case config (docs/CONFIG.md): the kind of end-of-run report and its keys.
#include <algorithm>
#include <cmath>

#include "io/case_config_sections.hpp"

namespace dem::io::detail {

using core::str;

namespace {

// [report] kind = "direct_shear" (docs/CONFIG.md).
void read_direct_shear_report(const TomlTable& t, CaseConfig& c) {
  ReportConfig& r = c.report;
  const std::string stage = t.string("shear_stage");
  for (std::size_t k = 0; k < c.stages.size(); ++k)
    if (c.stages[k].name == stage) r.shear_stage = static_cast<int>(k);
  t.require(r.shear_stage >= 0, "shear_stage", "names no [[stages]] entry");
  const StageConfig& shear = c.stages[r.shear_stage];
  r.length = t.number("length");
  t.require(r.length > 0.0, "length", "must be > 0 (m): the box size L across the slide");
  r.width_along = t.number("width");
  t.require(r.width_along > 0.0, "width", "must be > 0 (m): the box size B along the slide");
  r.residual_from = 1e-3 * t.number("residual_from_mm");
  t.require(r.residual_from >= 0.0, "residual_from_mm", "must be >= 0 (mm of slide)");
  r.peak_window = 1e-3 * t.number("peak_window_mm", 1.0);
  t.require(r.peak_window >= 0.0, "peak_window_mm", "must be >= 0 (mm of slide)");
  for (const TomlTable& b : t.array_of_tables("boxes")) {
    ReportConfig::ShearBox box;
    auto wall = [&](const char* key) {
      const std::string name = b.string(key);
      b.require(wall_index(c, name) >= 0, key, "names no [[walls]] entry");
      return name;
    };
    box.lower = wall("lower");
    box.upper = wall("upper");
    box.platen = wall("platen");
    b.require(shear.wall_velocities.count(box.lower) == 1, "lower",
              str("must be moved by the shear stage '", stage, "' (a velocity there)"));
    b.require(shear.wall_servos.count(box.platen) == 1, "platen",
              str("must be servo-controlled in the shear stage '", stage, "'"));
    b.finish();
    r.boxes.push_back(box);
  }
  t.require(!r.boxes.empty(), "boxes", "must list at least one box { lower, upper, platen }");
  if (t.has("fabric_box")) {
    r.fabric_wall = t.string("fabric_box");
    const bool lower = std::any_of(r.boxes.begin(), r.boxes.end(),
                                   [&](const auto& b) { return b.lower == r.fabric_wall; });
    t.require(lower, "fabric_box", "must name the lower wall of one of the boxes");
    r.fabric_region = read_box(t, "fabric_region");
    const auto at = t.numbers("fabric_at_mm", 0);
    for (double mm : at) r.fabric_at.push_back(1e-3 * mm);
    t.require(!r.fabric_at.empty() && std::is_sorted(r.fabric_at.begin(), r.fabric_at.end()) &&
                  r.fabric_at.front() >= 0.0,
              "fabric_at_mm", "must be a non-empty increasing list of slides >= 0 (mm)");
  }
}

// [report] kind = "footing" (docs/CONFIG.md).
void read_footing_report(const TomlTable& t, CaseConfig& c) {
  ReportConfig& r = c.report;
  r.footing = t.string("footing");
  t.require(wall_index(c, r.footing) >= 0, "footing", "names no [[walls]] entry");
  r.footing_area = t.number("area");
  t.require(r.footing_area > 0.0, "area", "must be > 0 (m^2): the footing area of the model");
  const std::string stage = t.string("load_stage");
  for (std::size_t k = 0; k < c.stages.size(); ++k)
    if (c.stages[k].name == stage) r.load_stage = static_cast<int>(k);
  t.require(r.load_stage >= 0, "load_stage", "names no [[stages]] entry");
  r.soil = t.string("soil");
  t.require(has_named(c.selections, r.soil), "soil", "names no [[selections]] entry");
  if (t.has("geogrid_layers")) r.geogrid_layers = t.strings("geogrid_layers");
  for (const std::string& name : r.geogrid_layers)
    t.require(has_named(c.selections, name), "geogrid_layers", str("'", name, "' names no [[selections]] entry"));
  if (t.has("settlement_at_MPa")) {
    r.settlement_pressures.clear();
    for (double mpa : t.numbers("settlement_at_MPa", 0)) r.settlement_pressures.push_back(1e6 * mpa);
    t.require(!r.settlement_pressures.empty() &&
                  std::is_sorted(r.settlement_pressures.begin(), r.settlement_pressures.end()) &&
                  r.settlement_pressures.front() > 0.0,
              "settlement_at_MPa", "must be a non-empty increasing list of pressures > 0 (MPa)");
  }
}

}  // namespace

void read_report(const TomlTable& top, CaseConfig& c) {
  const auto t = top.table("report");
  if (!t) return;
  ReportConfig& r = c.report;
  r.kind = t->string("kind");
  auto selection = [&](const char* key) {
    const std::string name = t->string(key);
    t->require(has_named(c.selections, name), key, "names no [[selections]] entry");
    return name;
  };
  if (r.kind == "tensile") {
    r.direction = t->string("direction");
    r.clamp_lo = selection("clamp_lo");
    r.clamp_hi = selection("clamp_hi");
    const std::string axis = t->string("axis", "x");
    t->require(axis == "x" || axis == "y" || axis == "z", "axis", "must be \"x\", \"y\" or \"z\"");
    r.axis = axis[0] - 'x';
    r.width = t->number("width");
    t->require(r.width > 0.0 && std::isfinite(r.width), "width", "must be > 0 (m): the specimen width");
  } else if (r.kind == "cantilever") {
    r.tip = selection("tip");
  } else if (r.kind == "triaxial") {
    auto wall = [&](const char* key, const char* type) {
      const std::string name = t->string(key);
      const auto it = std::find_if(c.walls.begin(), c.walls.end(),
                                   [&](const WallConfig& w) { return w.name == name; });
      t->require(it != c.walls.end(), key, "names no [[walls]] entry");
      t->require(it->type == type, key, str("must name a ", type, " wall ('", name, "' is a ",
                                            it->type, ")"));
      return name;
    };
    r.top = wall("top", "plane");
    r.bottom = wall("bottom", "plane");
    r.cylinder = wall("cylinder", "cylinder");
    auto stage = [&](const char* key) {
      const std::string name = t->string(key);
      for (std::size_t k = 0; k < c.stages.size(); ++k)
        if (c.stages[k].name == name) return static_cast<int>(k);
      t->fail(key, str("'", name, "' names no [[stages]] entry"));
    };
    r.load_stage = stage("load_stage");
    r.unload_stage = stage("unload_stage");
    if (t->has("reload_stage")) r.reload_stage = stage("reload_stage");
    t->require(r.unload_stage > r.load_stage, "unload_stage", "must come after load_stage");
    t->require(r.reload_stage < 0 || r.reload_stage > r.unload_stage, "reload_stage",
               "must come after unload_stage");
  } else if (r.kind == "direct_shear") {
    read_direct_shear_report(*t, c);
  } else if (r.kind == "footing") {
    read_footing_report(*t, c);
  } else {
    t->fail("kind", "must be \"tensile\", \"cantilever\", \"triaxial\", \"direct_shear\" or \"footing\"");
  }
  t->finish();
}

}  // namespace dem::io::detail
