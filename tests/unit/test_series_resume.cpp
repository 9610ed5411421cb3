// series.csv on a restart (io::SeriesWriter::resume): the rows after the checkpoint's step are
// dropped, and a file of another layout (a changed config) is kept, not overwritten.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "io/run_outputs.hpp"

namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST_CASE("a restart keeps the series rows up to its step and appends after them", "[unit][series]") {
  const fs::path dir = fresh_dir("dem_series_trim");
  const fs::path path = dir / "series.csv";
  std::ofstream(path) << "step,time\n100,0.1\n200,0.2\n300,0.3\n40";  // a row cut short at the end
  dem::io::SeriesWriter w;
  CHECK(w.resume(path, {"step", "time"}, true, 200).empty());
  w.row({250, 0.25});
  w.flush();
  CHECK(read(path) == "step,time\n100,0.1\n200,0.2\n250,0.25\n");
  fs::remove_all(dir);
}

TEST_CASE("a restart with other series columns keeps the old series under another name", "[unit][series]") {
  const fs::path dir = fresh_dir("dem_series_layout");
  const fs::path path = dir / "series.csv";
  const std::string old = "step,time,sheet_z\n100,0.1,0.5\n200,0.2,0.4\n";
  std::ofstream(path) << old;
  dem::io::SeriesWriter w;
  const std::string note = w.resume(path, {"step", "time"}, true, 200);
  CHECK(note.find("other columns") != std::string::npos);
  CHECK(note.find("series_to_step_200.csv") != std::string::npos);
  w.row({300, 0.375});
  w.flush();
  CHECK(read(path) == "step,time\n300,0.375\n");
  CHECK(read(dir / "series_to_step_200.csv") == old);
  fs::remove_all(dir);
}
