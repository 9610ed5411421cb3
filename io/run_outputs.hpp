// Plain-text outputs of a run, written by rank 0: series.csv (one row per output interval) and
// JSON documents written atomically (to a temporary name, then renamed), so a crash never leaves
// a half-written summary.json.
#pragma once
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dem::io {

class SeriesWriter {
 public:
  SeriesWriter() = default;
  // Opens (truncates) the file and writes the header; enabled only where `active` (rank 0).
  void open(const std::filesystem::path& path, const std::vector<std::string>& columns, bool active);
  // For a restart: keeps the header and the complete rows of an existing file up to last_step
  // (what the run had written when its checkpoint was taken) and appends after them. Returns a
  // note for the user when the file was missing or did not match (it is then started afresh, and
  // a file of other columns is kept as <stem>_to_step_<last_step>.csv).
  std::string resume(const std::filesystem::path& path, const std::vector<std::string>& columns,
                     bool active, std::int64_t last_step);
  void row(const std::vector<double>& values);
  void flush();

 private:
  std::ofstream out_;
  std::string header(const std::vector<std::string>& columns) const;
  std::size_t columns_ = 0;
  bool active_ = false;
};

// Writes a file through `write` to PATH.partial, then renames it to PATH, so a reader never
// sees it half-written; throws core::RuntimeFault when it cannot be written.
void write_text_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);
void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& doc);

}  // namespace dem::io
