// [[bond_models]], explicit [[bonds]] and [[selections]] of a case config (docs/CONFIG.md);
// called by read_case_config (io/case_config_reader.cpp) after [[bodies]] are read.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "io/case_config.hpp"
#include "io/case_config_sections.hpp"
#include "io/toml_reader.hpp"

namespace dem::io::detail {

using core::str;

void read_bond_models(const TomlTable& top, CaseConfig& c) {
  for (const TomlTable& t : top.array_of_tables("bond_models")) {
    core::BondModel m;
    m.name = t.string("name");
    if (has_named(c.bond_models, m.name)) t.fail("name", "a bond model of this name is already defined");
    auto positive = [&](const char* key) {
      const double v = t.number(key);
      t.require(v > 0.0 && std::isfinite(v), key, "must be > 0");
      return v;
    };
    m.emod = positive("emod");
    m.kratio = positive("kratio");
    m.tensile_strength = positive("tensile_strength");
    m.cohesion = positive("cohesion");
    const double phi = t.number("friction_angle", 0.0);
    t.require(phi >= 0.0 && phi < 90.0, "friction_angle", "must be in [0, 90) degrees");
    m.friction_angle = phi * std::numbers::pi / 180.0;
    m.radius_multiplier = t.number("radius_multiplier", 1.0);
    t.require(m.radius_multiplier > 0.0 && std::isfinite(m.radius_multiplier), "radius_multiplier", "must be > 0");
    m.moment_factor = t.number("moment_factor", 1.0);
    t.require(m.moment_factor >= 0.0 && m.moment_factor <= 1.0, "moment_factor", "must be in [0, 1]");
    t.finish();
    c.bond_models.push_back(m);
  }
}

void read_explicit_bonds(const TomlTable& top, CaseConfig& c) {
  for (const TomlTable& t : top.array_of_tables("bonds")) {
    ExplicitBonds b;
    b.where = t.location() + ": " + t.path();
    b.model = t.string("model");
    t.require(has_named(c.bond_models, b.model), "model", "names no [[bond_models]] entry");
    const bool with_pebbles = t.has("pebble_pairs");
    if (with_pebbles == t.has("pairs"))
      t.fail("pairs", "give either pairs = [[gid_a, gid_b], ...] (pebble 0 of each body) or "
                      "pebble_pairs = [[gid_a, pebble_a, gid_b, pebble_b], ...]");
    const auto rows = with_pebbles ? t.number_rows("pebble_pairs", 4) : t.number_rows("pairs", 2);
    for (const auto& r : rows) {
      std::array<std::int64_t, 4> p{};
      for (std::size_t k = 0; k < r.size(); ++k) {
        t.require(r[k] >= 0 && r[k] == std::floor(r[k]), with_pebbles ? "pebble_pairs" : "pairs",
                  "entries must be non-negative integers (body gids from 1, pebble indices from 0)");
        p[with_pebbles ? k : 2 * k] = static_cast<std::int64_t>(r[k]);
      }
      b.pairs.push_back(p);
    }
    t.finish();
    c.bonds.push_back(b);
  }
}

void read_selections(const TomlTable& top, CaseConfig& c) {
  for (const TomlTable& t : top.array_of_tables("selections")) {
    SelectionConfig sel;
    sel.where = t.location() + ": " + t.path();
    sel.name = t.string("name");
    if (has_named(c.selections, sel.name)) t.fail("name", "a selection of this name is already defined");
    if (t.has("of")) {
      sel.of = t.strings("of");
      for (const std::string& g : sel.of) {
        t.require(has_named(c.bodies, g), "of", str("'", g, "' names no [[bodies]] group (give the group a name)"));
      }
    }
    if (t.has("region")) sel.region = read_box(t, "region");
    t.finish();
    c.selections.push_back(sel);
  }
}

}  // namespace dem::io::detail
