#include "io/run_outputs.hpp"

#include <cstdio>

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
  for (std::size_t k = 0; k < columns.size(); ++k) out_ << (k ? "," : "") << columns[k];
  out_ << '\n';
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

void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& doc) {
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw core::RuntimeFault(core::str("cannot write ", tmp.string()));
    out << doc.dump(2) << '\n';
    out.flush();
    if (!out) throw core::RuntimeFault(core::str("write failed: ", tmp.string()));
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace dem::io
