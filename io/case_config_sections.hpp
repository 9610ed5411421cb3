// Pieces of the case-config reader (io/case_config_reader.cpp) shared with the files that read
// some sections each (io/report_config_reader.cpp: [report]; io/bond_selection_config_reader.cpp).
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "core/packing.hpp"
#include "io/case_config.hpp"
#include "io/toml_reader.hpp"

namespace dem::io::detail {

// True when an entry of `entries` (anything with a `name`) is called `name`.
template <typename Named>
bool has_named(const std::vector<Named>& entries, const std::string& name) {
  return std::any_of(entries.begin(), entries.end(), [&](const Named& e) { return e.name == name; });
}

// A `{ lo = vec3, hi = vec3 }` table with hi > lo on every axis.
core::BoxRegion read_box(const TomlTable& parent, const std::string& key);
// Index of the [[walls]] entry of that name, -1 if none.
int wall_index(const CaseConfig& c, const std::string& name);
// [[bond_models]], explicit [[bonds]] (after [[bodies]]) and [[selections]]
// (io/bond_selection_config_reader.cpp).
void read_bond_models(const TomlTable& top, CaseConfig& c);
void read_explicit_bonds(const TomlTable& top, CaseConfig& c);
void read_selections(const TomlTable& top, CaseConfig& c);
// [report] (docs/CONFIG.md), after [[walls]], [[selections]] and [[stages]] are read.
void read_report(const TomlTable& top, CaseConfig& c);

}  // namespace dem::io::detail
