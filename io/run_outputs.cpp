#include "io/run_outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "core/errors.hpp"

namespace dem::io {

void SeriesWriter::open(const std::filesystem::path& path, const std::vector<std::string>& columns,
                        bool active) {
  active_ = active;
  columns_ = columns.size();
  if (!active_) return;
  out_.open(path, std::ios::trunc);
  if (!out_) throw core::RuntimeFault(core::str("cannot write ", path.string()));
  out_.precision(17);
  out_ << header(columns) << '\n';
}

std::string SeriesWriter::header(const std::vector<std::string>& columns) const {
  std::string text;
  for (std::size_t k = 0; k < columns.size(); ++k) text += (k ? "," : "") + columns[k];
  return text;
}

std::string SeriesWriter::resume(const std::filesystem::path& path,
                                 const std::vector<std::string>& columns, bool active,
                                 std::int64_t last_step) {
  if (!active) {
    open(path, columns, false);
    return "";
  }
  columns_ = columns.size();
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line) || line != header(columns)) {
    std::string kept_as;
    if (in) {  // another layout (a changed config): keep the old rows beside the new series
      in.close();
      const std::filesystem::path old =
          path.parent_path() / core::str(path.stem().string(), "_to_step_", last_step, ".csv");
      std::filesystem::rename(path, old);
      kept_as = core::str(" (the old one is kept as ", old.string(), ")");
    }
    open(path, columns, true);
    return core::str(path.string(), kept_as.empty() ? " is missing" : " has other columns",
                     ": the series starts again at the restart", kept_as);
  }
  std::vector<std::string> kept{line};
  while (std::getline(in, line) && !in.eof()) {  // the last line may be cut short: only whole ones
    if (static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1 != columns_) break;
    if (std::strtod(line.c_str(), nullptr) > static_cast<double>(last_step)) break;
    kept.push_back(line);
  }
  in.close();
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const std::string& k : kept) out << k << '\n';
    out.flush();
    if (!out) throw core::RuntimeFault(core::str("cannot write ", tmp.string()));
  }
  std::filesystem::rename(tmp, path);
  active_ = true;
  out_.open(path, std::ios::app);
  if (!out_) throw core::RuntimeFault(core::str("cannot write ", path.string()));
  out_.precision(17);
  return "";
}

void SeriesWriter::row(const std::vector<double>& values) {
  if (!active_) return;
  DEM_CHECK(values.size() == columns_, "series row has ", values.size(), " values for ", columns_,
            " columns");
  for (std::size_t k = 0; k < values.size(); ++k) out_ << (k ? "," : "") << values[k];
  out_ << '\n';
}

void SeriesWriter::flush() {
  if (active_) out_.flush();
}

void write_text_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw core::RuntimeFault(core::str("cannot write ", tmp.string()));
    write(out);
    out.flush();
    if (!out) throw core::RuntimeFault(core::str("write failed: ", tmp.string()));
  }
  std::filesystem::rename(tmp, path);
}

void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& doc) {
  write_text_atomically(path, [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
}

}  // namespace dem::io
