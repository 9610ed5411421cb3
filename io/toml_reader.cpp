#include "io/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dem::io {

using core::InputError;
using core::str;

std::string where(const toml::node& node, const std::string& file) {
  const auto& src = node.source();
  if (src.path && *src.path == "--set") return "--set";
  if (src.begin.line == 0) return file;
  return str(file, ":", src.begin.line, ":", src.begin.column);
}

TomlTable::TomlTable(const toml::table& table, std::string file, std::string path,
                     std::shared_ptr<const OverrideSources> overrides)
    : table_(table), file_(std::move(file)), path_(std::move(path)), overrides_(std::move(overrides)) {}

std::string TomlTable::place_of(const toml::node& node, const std::string& key) const {
  if (overrides_) {
    const auto it = overrides_->find(key_path(key));
    if (it != overrides_->end()) return "--set " + it->second;
  }
  return where(node, file_);
}

namespace {
// Levenshtein distance, to suggest the key a user probably meant.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string TomlTable::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string TomlTable::place(const std::string& key) const {
  const toml::node* n = table_.get(key);
  return place_of(n ? *n : static_cast<const toml::node&>(table_), key);
}

std::string TomlTable::value_text(const std::string& key) const {
  const toml::node* n = table_.get(key);
  if (!n) return "";
  std::ostringstream out;
  n->visit([&](const auto& v) { out << v; });
  return out.str();
}

void TomlTable::fail(const std::string& key, const std::string& message) const {
  const std::string value = value_text(key);
  throw InputError(str(place(key), ": key '", key_path(key), "'",
                       value.empty() ? std::string() : " = " + value, ": ", message));
}

void TomlTable::require(bool ok, const std::string& key, const std::string& allowed) const {
  if (!ok) fail(key, allowed);
}

const toml::node& TomlTable::node(const std::string& key) const {
  read_.insert(key);
  const toml::node* n = table_.get(key);
  if (!n) {
    std::string hint;
    for (const auto& [k, v] : table_)
      if (edit_distance(std::string(k.str()), key) <= 2)
        hint = str(" (found '", k.str(), "' at ", where(v, file_), ": a misspelling?)");
    throw InputError(str(where(table_, file_), ": missing required key '", key_path(key), "'", hint));
  }
  return *n;
}

double TomlTable::number(const std::string& key) const {
  const toml::node& n = node(key);
  if (auto v = n.value_exact<double>()) {
    if (!std::isfinite(*v)) fail(key, "expected a finite number");
    return *v;
  }
  if (auto v = n.value_exact<std::int64_t>()) return static_cast<double>(*v);
  fail(key, "expected a number");
}

double TomlTable::number(const std::string& key, double fallback) const {
  read_.insert(key);
  return has(key) ? number(key) : fallback;
}

std::int64_t TomlTable::integer(const std::string& key) const {
  const toml::node& n = node(key);
  if (auto v = n.value_exact<std::int64_t>()) return *v;
  fail(key, "expected an integer");
}

std::int64_t TomlTable::integer(const std::string& key, std::int64_t fallback) const {
  read_.insert(key);
  return has(key) ? integer(key) : fallback;
}

bool TomlTable::boolean(const std::string& key, bool fallback) const {
  read_.insert(key);
  if (!has(key)) return fallback;
  if (auto v = node(key).value_exact<bool>()) return *v;
  fail(key, "expected true or false");
}

std::string TomlTable::string(const std::string& key) const {
  if (auto v = node(key).value_exact<std::string>()) return *v;
  fail(key, "expected a string");
}

std::string TomlTable::string(const std::string& key, const std::string& fallback) const {
  read_.insert(key);
  return has(key) ? string(key) : fallback;
}

std::vector<double> TomlTable::numbers(const std::string& key, std::size_t count) const {
  const toml::array* a = node(key).as_array();
  if (!a || (count > 0 && a->size() != count))
    fail(key, count > 0 ? str("expected an array of ", count, " numbers") : "expected an array");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (auto v = e.value_exact<double>()) out.push_back(*v);
    else if (auto i = e.value_exact<std::int64_t>()) out.push_back(static_cast<double>(*i));
    else fail(key, "expected numbers in the array");
  }
  return out;
}

std::vector<std::vector<double>> TomlTable::number_rows(const std::string& key,
                                                        std::size_t width) const {
  const toml::array* a = node(key).as_array();
  const std::string expected = str("expected an array of arrays of ", width, " numbers");
  if (!a || a->empty()) fail(key, expected);
  std::vector<std::vector<double>> rows;
  for (const toml::node& row : *a) {
    const toml::array* r = row.as_array();
    if (!r || r->size() != width) fail(key, str(expected, " (row ", rows.size() + 1, ")"));
    std::vector<double> out;
    for (const toml::node& e : *r) {
      if (auto v = e.value_exact<double>()) out.push_back(*v);
      else if (auto i = e.value_exact<std::int64_t>()) out.push_back(static_cast<double>(*i));
      else fail(key, str(expected, " (row ", rows.size() + 1, ")"));
    }
    rows.push_back(std::move(out));
  }
  return rows;
}

core::Vec3 TomlTable::vec3(const std::string& key) const {
  const auto v = numbers(key, 3);
  const core::Vec3 out(v[0], v[1], v[2]);
  if (!out.allFinite()) fail(key, "expected three finite numbers");
  return out;
}

core::Vec3 TomlTable::vec3(const std::string& key, const core::Vec3& fallback) const {
  read_.insert(key);
  return has(key) ? vec3(key) : fallback;
}

std::vector<std::string> TomlTable::strings(const std::string& key) const {
  const toml::array* a = node(key).as_array();
  if (!a) fail(key, "expected an array of strings");
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    if (auto v = e.value_exact<std::string>()) out.push_back(*v);
    else fail(key, "expected strings in the array");
  }
  return out;
}

std::optional<TomlTable> TomlTable::table(const std::string& key) const {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  const toml::table* t = node(key).as_table();
  if (!t) fail(key, "expected a table");
  return TomlTable(*t, file_, key_path(key), overrides_);
}

std::vector<TomlTable> TomlTable::array_of_tables(const std::string& key) const {
  read_.insert(key);
  std::vector<TomlTable> out;
  if (!has(key)) return out;
  const toml::array* a = node(key).as_array();
  if (!a) fail(key, "expected an array of tables ([[" + key + "]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = (*a)[i].as_table();
    if (!t) fail(key, "expected an array of tables ([[" + key + "]])");
    out.emplace_back(*t, file_, str(key_path(key), "[", i, "]"), overrides_);
  }
  return out;
}

std::optional<double> TomlTable::number_or_string(const std::string& key, std::string* text) const {
  const toml::node& n = node(key);
  if (auto s = n.value_exact<std::string>()) {
    *text = *s;
    return std::nullopt;
  }
  return number(key);
}

std::vector<std::string> TomlTable::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : table_) {
    out.emplace_back(k.str());
    read_.insert(std::string(k.str()));
  }
  return out;
}

void TomlTable::finish() const {
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (!read_.count(key))
      throw InputError(str(place_of(v, key), ": unknown key '", key_path(key),
                           "' (check the spelling; see docs/CONFIG.md for the allowed keys)"));
  }
}

}  // namespace dem::io
