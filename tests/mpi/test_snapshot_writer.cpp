// MPI test of io::SnapshotWriter on 1, 2 or 3 ranks (mpirun -np N): ten pebbles are split over
// the ranks unevenly (one rank owns none), written collectively, and read back on rank 0 with the
// HDF5 C API; every value must come back in rank order, bit for bit. Failures are reduced over
// the ranks so every rank exits with the same code. Output stays in $DEM_TEST_OUTPUT_DIR (default
// <tmp>/dem_test_snapshot_writer_npN) for tests/mpi/read_snapshots_paraview.py.
#include <hdf5.h>

#include <catch2/catch.hpp>

#include "mpi_test_main.hpp"
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <regex>
#include <sstream>

#include "core/errors.hpp"
#include "io/snapshot_writer.hpp"

namespace {

using dem::testing::world_rank;
using dem::testing::world_size;

namespace fs = std::filesystem;
using dem::io::PebbleSnapshot;
using dem::io::SnapshotEntry;
using dem::io::SnapshotWriter;

constexpr int kPebbles = 10;

fs::path output_root() {
  if (const char* dir = std::getenv("DEM_TEST_OUTPUT_DIR")) return dir;
  return fs::temp_directory_path() / ("dem_test_snapshot_writer_np" + std::to_string(world_size()));
}

// Pebble `i` (0..9) of snapshot `k`: values no two fields or pebbles share.
std::int64_t gid_of(int i) { return 1000 + 7 * i; }
double radius_of(int i) { return 0.002 + 0.001 * (i % 3); }  // range [0.002, 0.004]
std::array<double, 3> position_of(int i, int k) {
  return {0.1 * i + k, 0.2 * i, -0.3 * i + 0.01 * k};
}
std::array<double, 3> velocity_of(int i, int k) { return {0.01 * i, -0.02 * i, k + 0.5}; }
std::array<double, 3> spin_of(int i, int k) { return {1.0 * k, 1.5 * i, -2.0 * i}; }
double angle_of(int i, int k) { return 10.0 * i + k; }

// The pebbles `rank` owns in snapshot `k`, in the order it gives them: uneven splits, a rank
// with none (rank 1 of 3 in snapshot 0, rank 0 of 2 in snapshot 1), and snapshot 1 given in
// descending gid order, which the writer must keep as given.
std::vector<int> owned(int rank, int size, int k) {
  std::vector<int> counts;
  if (size == 1) counts = {kPebbles};
  if (size == 2) counts = k == 0 ? std::vector<int>{6, 4} : std::vector<int>{0, 10};
  if (size == 3) counts = k == 0 ? std::vector<int>{3, 0, 7} : std::vector<int>{5, 5, 0};
  if (counts.empty()) {  // any other size: blocks as even as they come
    for (int r = 0; r < size; ++r)
      counts.push_back((r + 1) * kPebbles / size - r * kPebbles / size);
  }
  const int first = std::accumulate(counts.begin(), counts.begin() + rank, 0);
  std::vector<int> mine(counts[rank]);
  std::iota(mine.begin(), mine.end(), first);
  if (k == 1) std::reverse(mine.begin(), mine.end());
  return mine;
}

// The order the records must have in the file: every rank's list, in rank order.
std::vector<int> file_order(int size, int k) {
  std::vector<int> order;
  for (int r = 0; r < size; ++r) {
    const std::vector<int> mine = owned(r, size, k);
    order.insert(order.end(), mine.begin(), mine.end());
  }
  return order;
}

// Structure of arrays for a list of pebbles, laid out the way the writer expects.
struct PebbleArrays {
  std::vector<std::int64_t> gid;
  std::vector<double> position, radius, velocity, spin, angle;

  PebbleArrays(const std::vector<int>& pebbles, int k) {
    for (const int i : pebbles) {
      gid.push_back(gid_of(i));
      radius.push_back(radius_of(i));
      angle.push_back(angle_of(i, k));
      for (int d = 0; d < 3; ++d) {
        position.push_back(position_of(i, k)[d]);
        velocity.push_back(velocity_of(i, k)[d]);
        spin.push_back(spin_of(i, k)[d]);
      }
    }
  }
  PebbleSnapshot view(bool with_angle) const {
    return {gid,    position,
            radius, velocity,
            spin,   with_angle ? std::span<const double>(angle) : std::span<const double>()};
  }
};

template <typename T>
struct Dataset {
  std::vector<hsize_t> dims;
  std::vector<T> values;
};

template <typename T>
Dataset<T> read_dataset(hid_t file, const char* name, hid_t mem_type) {
  INFO("dataset /" << name);
  Dataset<T> out;
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  CHECK(set >= 0);
  if (set < 0) return out;
  const hid_t space = H5Dget_space(set);
  CHECK(space >= 0);
  out.dims.resize(static_cast<std::size_t>(std::max(H5Sget_simple_extent_ndims(space), 0)));
  CHECK(H5Sget_simple_extent_dims(space, out.dims.data(), nullptr) >= 0);
  out.values.resize(
      std::accumulate(out.dims.begin(), out.dims.end(), hsize_t{1}, std::multiplies<hsize_t>()));
  CHECK(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()) >= 0);
  CHECK(H5Sclose(space) >= 0);
  CHECK(H5Dclose(set) >= 0);
  return out;
}

template <typename T>
T read_attribute(hid_t file, const char* name, hid_t mem_type) {
  T value{};
  const hid_t attribute = H5Aopen(file, name, H5P_DEFAULT);
  CHECK(attribute >= 0);
  if (attribute < 0) return value;
  CHECK(H5Aread(attribute, mem_type, &value) >= 0);
  CHECK(H5Aclose(attribute) >= 0);
  return value;
}

// Rank 0: snapshot k of the series must hold exactly the records of file_order(size, k).
void check_snapshot_file(const fs::path& path, int size, int k, long step, double time,
                         bool with_angle) {
  INFO("file " << path);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);  // rank 0 only, no collective follows inside this function
  const PebbleArrays expected(file_order(size, k), k);
  const std::vector<hsize_t> vectors = {kPebbles, 3};
  const std::vector<hsize_t> scalars = {kPebbles};

  const auto gid = read_dataset<std::int64_t>(file, "body_gid", H5T_NATIVE_INT64);
  CHECK(gid.dims == scalars);
  CHECK(gid.values == expected.gid);
  const auto radius = read_dataset<double>(file, "radius", H5T_NATIVE_DOUBLE);
  CHECK(radius.dims == scalars);
  CHECK(radius.values == expected.radius);
  for (const auto& [name, values] :
       {std::pair{"position", &expected.position}, std::pair{"velocity", &expected.velocity},
        std::pair{"angular_velocity", &expected.spin}}) {
    const auto read = read_dataset<double>(file, name, H5T_NATIVE_DOUBLE);
    CHECK(read.dims == vectors);
    CHECK(read.values == *values);
  }
  const htri_t has_angle = H5Lexists(file, "rotation_angle", H5P_DEFAULT);
  CHECK(has_angle == (with_angle ? 1 : 0));
  if (with_angle && has_angle > 0) {
    const auto angle = read_dataset<double>(file, "rotation_angle", H5T_NATIVE_DOUBLE);
    CHECK(angle.dims == scalars);
    CHECK(angle.values == expected.angle);
  }
  CHECK(read_attribute<std::int64_t>(file, "step", H5T_NATIVE_INT64) == step);
  CHECK(read_attribute<double>(file, "time", H5T_NATIVE_DOUBLE) == time);
  CHECK(H5Fclose(file) >= 0);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> all_matches(const std::string& text, const std::string& pattern) {
  const std::regex expression(pattern);
  std::vector<std::string> found;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), expression);
       it != std::sregex_iterator(); ++it)
    found.push_back((*it)[1].str());
  return found;
}

// Rank 0: the index lists one grid per entry, with its time, reading only relative file names.
void check_index(const fs::path& xdmf, const std::vector<SnapshotEntry>& entries,
                 std::size_t grids_with_angle) {
  INFO("index " << xdmf);
  REQUIRE(fs::is_regular_file(xdmf));
  const std::string text = read_text(xdmf);
  CHECK(text.find("GridType=\"Collection\" CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(all_matches(text, "GridType=\"(Uniform)\"").size() == entries.size());
  CHECK(all_matches(text, "TopologyType=\"(Polyvertex)\"").size() == entries.size());
  const std::vector<std::string> times = all_matches(text, "<Time Value=\"([^\"]+)\"");
  REQUIRE(times.size() == entries.size());
  std::vector<std::string> sources;
  for (std::size_t g = 0; g < entries.size(); ++g) {
    CHECK(std::strtod(times[g].c_str(), nullptr) == entries[g].time);
    sources.push_back(entries[g].file);
  }
  for (const std::string& item : all_matches(text, "<DataItem[^>]*>([^<]*)</DataItem>")) {
    const std::string file = item.substr(0, item.find(':'));
    INFO("data item " << item);
    CHECK(std::find(sources.begin(), sources.end(), file) != sources.end());
    CHECK(fs::path(file).is_relative());
    CHECK(file.find('/') == std::string::npos);
  }
  CHECK(all_matches(text, "Attribute Name=\"(rotation_angle)\"").size() == grids_with_angle);
}

// Rank 0: nothing half-written is left behind.
void check_no_leftovers(const fs::path& dir) {
  for (const auto& item : fs::directory_iterator(dir)) {
    const std::string name = item.path().filename().string();
    INFO("file " << name);
    CHECK(name.find(".partial") == std::string::npos);
    CHECK(name.find(".tmp") == std::string::npos);
  }
}

// Collective: writes snapshot k of the test series at (step, time).
void write_snapshot(SnapshotWriter& writer, int k, long step, double time, bool with_angle) {
  const PebbleArrays mine(owned(world_rank(), world_size(), k), k);
  writer.write(mine.view(with_angle), step, time);
}

}  // namespace

TEST_CASE("snapshots hold every rank's pebbles in rank order, indexed by a temporal XDMF",
          "[mpi][io][snapshot]") {
  const int size = world_size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    const fs::path dir = output_root() / "series";
    SnapshotWriter writer(MPI_COMM_WORLD, dir);
    write_snapshot(writer, 0, 0, 0.0, true);
    write_snapshot(writer, 1, 250, 0.0125, false);

    const std::vector<SnapshotEntry> entries = writer.entries();
    REQUIRE(entries.size() == 2);  // same on every rank, so no rank is left in a collective
    CHECK(entries[0].file == "pebbles_000000000.h5");
    CHECK(entries[1].file == "pebbles_000000250.h5");
    CHECK(writer.xdmf_path() == dir / "pebbles.xdmf");
    if (world_rank() == 0) {
      check_snapshot_file(dir / entries[0].file, size, 0, 0, 0.0, true);
      check_snapshot_file(dir / entries[1].file, size, 1, 250, 0.0125, false);
      check_index(writer.xdmf_path(), entries, 1);
      check_no_leftovers(dir);
    }
  }
}

TEST_CASE("a restarted writer adopts the earlier snapshots and replaces a step written again",
          "[mpi][io][snapshot]") {
  const int size = world_size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    const fs::path dir = output_root() / "restart";
    std::vector<SnapshotEntry> before;
    {
      SnapshotWriter first(MPI_COMM_WORLD, dir, "grid");
      write_snapshot(first, 0, 100, 0.5, true);
      write_snapshot(first, 1, 200, 1.0, true);
      before = first.entries();
    }
    SnapshotWriter resumed(MPI_COMM_WORLD, dir, "grid");
    resumed.adopt_existing({before[1], before[0]});  // any order: kept sorted by step
    write_snapshot(resumed, 1, 300, 1.5, false);
    write_snapshot(resumed, 0, 300, 1.5, true);  // the same step again replaces it

    const std::vector<SnapshotEntry> entries = resumed.entries();
    REQUIRE(entries.size() == 3);
    CHECK(entries[0].step == 100);
    CHECK(entries[1].step == 200);
    CHECK(entries[2].file == "grid_000000300.h5");
    if (world_rank() == 0) {
      check_snapshot_file(dir / entries[2].file, size, 0, 300, 1.5, true);
      check_index(resumed.xdmf_path(), entries, 3);
      check_no_leftovers(dir);
    }

    SnapshotWriter wrong(MPI_COMM_WORLD, dir, "grid");
    CHECK_THROWS_AS(wrong.adopt_existing({{400, 2.0, "grid_000000400.h5"}}), dem::core::InputError);
    CHECK_THROWS_WITH(wrong.adopt_existing({{999, 1.0, "grid_000000200.h5"}}),
                      Catch::Contains("holds step 200"));
    CHECK(wrong.entries().empty());
  }
}

TEST_CASE("inconsistent pebble arrays on one rank make every rank throw before writing",
          "[mpi][io][snapshot]") {
  const int size = world_size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    const fs::path dir = output_root() / "bad";
    SnapshotWriter writer(MPI_COMM_WORLD, dir);
    PebbleArrays mine(owned(world_rank(), size, 0), 0);
    if (world_rank() == size - 1) mine.position.push_back(1.0);
    CHECK_THROWS_AS(writer.write(mine.view(true), 7, 0.1), dem::core::InvariantError);

    PebbleArrays good(owned(world_rank(), size, 0), 0);
    const bool with_angle = world_rank() != size - 1;  // angles on some ranks only
    if (size > 1) {
      CHECK_THROWS_AS(writer.write(good.view(with_angle), 8, 0.1), dem::core::InvariantError);
      CHECK_THROWS_AS(writer.write(good.view(true), 9, world_rank() * 0.1),
                      dem::core::InvariantError);
    }
    CHECK_THROWS_AS(writer.write(good.view(true), -1, 0.1), dem::core::InvariantError);
    CHECK(writer.entries().empty());
    if (world_rank() == 0) CHECK(fs::is_empty(dir));
  }
}

TEST_CASE("a snapshot with no pebbles on any rank holds empty datasets, left out of the index",
          "[mpi][io][snapshot]") {
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    const fs::path dir = output_root() / "empty";
    SnapshotWriter writer(MPI_COMM_WORLD, dir);
    writer.write(PebbleSnapshot{}, 3, 0.25);
    CHECK(writer.entries().size() == 1);
    if (world_rank() == 0) {
      const hid_t file =
          H5Fopen((dir / "pebbles_000000003.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      REQUIRE(file >= 0);
      CHECK(read_dataset<double>(file, "position", H5T_NATIVE_DOUBLE).dims ==
            std::vector<hsize_t>{0, 3});
      CHECK(read_dataset<std::int64_t>(file, "body_gid", H5T_NATIVE_INT64).dims ==
            std::vector<hsize_t>{0});
      CHECK(H5Lexists(file, "rotation_angle", H5P_DEFAULT) == 0);
      CHECK(H5Fclose(file) >= 0);
      const std::string index = read_text(writer.xdmf_path());  // left out: ParaView fails on it
      CHECK(index.find("CollectionType=\"Temporal\"") != std::string::npos);
      CHECK(index.find("pebbles_000000003.h5") == std::string::npos);
      check_no_leftovers(dir);
    }
  }
}

void mpi_test_before_session() {
  if (world_rank() == 0) {
    fs::remove_all(output_root());
    fs::create_directories(output_root());
  }
  MPI_Barrier(MPI_COMM_WORLD);
}
