// Strict, typed access to a TOML table with error messages that name the place:
// "FILE:LINE:COL: key 'stages[1].max_steps' = -3: must be >= 1". Every key read is marked; once a
// table is done, finish() rejects the keys nobody read (unknown keys are errors, not ignored).
// Values set on the command line (--set) carry the source "--set" instead of a line.
#pragma once
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/errors.hpp"
#include "core/types.hpp"

namespace dem::io {

std::string where(const toml::node& node, const std::string& file);

// Key paths ("stages[1].max_steps") set by --set, with the assignment text, so that messages
// about them say "--set stages.settle.max_steps=-3" instead of a line of the file.
using OverrideSources = std::map<std::string, std::string>;

class TomlTable {
 public:
  TomlTable(const toml::table& table, std::string file, std::string path,
            std::shared_ptr<const OverrideSources> overrides = nullptr);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  std::string location() const { return where(table_, file_); }  // FILE:LINE:COL of the table
  std::string location_of(const std::string& key) const { return place(key); }
  std::string key_path(const std::string& key) const;
  bool has(const std::string& key) const { return table_.contains(key); }

  double number(const std::string& key) const;  // required
  double number(const std::string& key, double fallback) const;
  std::int64_t integer(const std::string& key) const;
  std::int64_t integer(const std::string& key, std::int64_t fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  core::Vec3 vec3(const std::string& key) const;
  core::Vec3 vec3(const std::string& key, const core::Vec3& fallback) const;
  std::vector<double> numbers(const std::string& key, std::size_t count) const;
  std::vector<std::string> strings(const std::string& key) const;
  // [[a, b, ...], ...]: a non-empty array of rows of `width` numbers each.
  std::vector<std::vector<double>> number_rows(const std::string& key, std::size_t width) const;
  std::optional<TomlTable> table(const std::string& key) const;
  std::vector<TomlTable> array_of_tables(const std::string& key) const;
  // A number or a string; the string branch returns nullopt and fills *text.
  std::optional<double> number_or_string(const std::string& key, std::string* text) const;
  // All keys of a table with free-form keys (e.g. names of materials); marks them read.
  std::vector<std::string> keys() const;

  // Range checks: throw InputError naming the key, its value and what is allowed.
  void require(bool ok, const std::string& key, const std::string& allowed) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  // Rejects keys that were never read.
  void finish() const;

 private:
  const toml::node& node(const std::string& key) const;
  std::string place(const std::string& key) const;
  std::string value_text(const std::string& key) const;

  std::string place_of(const toml::node& node, const std::string& key) const;

  const toml::table& table_;
  std::string file_;
  std::string path_;
  std::shared_ptr<const OverrideSources> overrides_;
  mutable std::set<std::string> read_;
};

}  // namespace dem::io
