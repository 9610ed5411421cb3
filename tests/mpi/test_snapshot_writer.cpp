// MPI test of io::SnapshotWriter on 1, 2 or 3 ranks (mpirun -np N): ten pebbles, seven contacts,
// five bonds and four wall triangles (snapshot_test_records.hpp) are split over the ranks unevenly
// (ranks with none of a kind; walls from rank 0 only), written collectively, and read back on
// rank 0 with the HDF5 C API; every value must come back in rank order, bit for bit, and each
// kind's XDMF index must list exactly the snapshots that hold some. Failures are reduced over the
// ranks so every rank exits with the same code. Output stays in $DEM_TEST_OUTPUT_DIR (default
// <tmp>/dem_test_snapshot_writer_npN) for tests/mpi/read_snapshots_paraview.py and
// check_snapshot_kinds_paraview.py.
#include <hdf5.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <regex>
#include <sstream>

#include "core/errors.hpp"
#include "h5_read.hpp"
#include "io/snapshot_writer.hpp"
#include "mpi_test_main.hpp"
#include "snapshot_test_records.hpp"

namespace {

using dem::testing::check_dataset;
using dem::testing::read_attribute;
using dem::testing::read_dataset;
using dem::testing::record_block;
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
  const std::vector<int> counts =
      dem::testing::record_split(size, kPebbles,
                                 {{kPebbles},
                                  k == 0 ? std::vector<int>{6, 4} : std::vector<int>{0, 10},
                                  k == 0 ? std::vector<int>{3, 0, 7} : std::vector<int>{5, 5, 0}});
  return record_block(rank, counts, k == 1);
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

namespace {

using dem::io::IndexedSnapshot;
using dem::io::SnapshotFrame;
using dem::io::SnapshotKind;
using dem::testing::BondArrays;
using dem::testing::ContactArrays;
using dem::testing::WallArrays;

constexpr int kContactRecords = 7, kBondRecords = 5, kWallTriangles = 4;

// Records of each kind per rank in snapshot k: rank 0 of 2 has no contacts in snapshot 0, no
// rank has bonds in snapshot 1, walls come from rank 0 only.
std::vector<int> contact_counts(int size, int k) {
  return dem::testing::record_split(
      size, kContactRecords,
      {{kContactRecords},
       k == 0 ? std::vector<int>{0, 7} : std::vector<int>{3, 4},
       k == 0 ? std::vector<int>{2, 5, 0} : std::vector<int>{0, 0, 7}});
}
std::vector<int> bond_counts(int size, int k) {
  std::vector<int> counts =
      dem::testing::record_split(size, kBondRecords, {{kBondRecords}, {5, 0}, {0, 3, 2}});
  if (k == 1) counts.assign(counts.size(), 0);
  return counts;
}
std::vector<int> wall_counts(int size, int) {
  std::vector<int> counts(static_cast<std::size_t>(size), 0);
  counts[0] = kWallTriangles;
  return counts;
}

using CountsOf = std::vector<int> (*)(int size, int k);

// The records `rank` gives in snapshot k (descending in snapshot 1); rank -1: every rank's, in
// rank order, which is the order the file must hold.
std::vector<int> given(CountsOf counts_of, int rank, int size, int k) {
  const std::vector<int> counts = counts_of(size, k);
  if (rank >= 0) return record_block(rank, counts, k == 1);
  std::vector<int> all;
  for (int r = 0; r < size; ++r) {
    const std::vector<int> mine = record_block(r, counts, k == 1);
    all.insert(all.end(), mine.begin(), mine.end());
  }
  return all;
}

// Every kind's records that `rank` gives in snapshot k (rank -1: the whole file).
struct FrameArrays {
  PebbleArrays pebbles;
  ContactArrays contacts;
  BondArrays bonds;
  WallArrays walls;
  FrameArrays(int rank, int size, int k)
      : pebbles(rank >= 0 ? owned(rank, size, k) : file_order(size, k), k),
        contacts(given(contact_counts, rank, size, k), k),
        bonds(given(bond_counts, rank, size, k), k),
        walls(given(wall_counts, rank, size, k), k) {}
  SnapshotFrame view() const {
    return {pebbles.view(true), contacts.view(), bonds.view(), walls.view()};
  }
};

// Rank 0: the contact, bond and wall groups of snapshot k hold every rank's records, bit for bit.
void check_kinds_in_file(const fs::path& path, int size, int k) {
  INFO("file " << path);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);  // rank 0 only
  const FrameArrays expected(-1, size, k);
  const ContactArrays& c = expected.contacts;
  check_dataset(file, "contacts/ends", H5T_NATIVE_DOUBLE, 3, c.ends);
  check_dataset(file, "contacts/normal_force", H5T_NATIVE_DOUBLE, 1, c.normal_force);
  check_dataset(file, "contacts/shear_force", H5T_NATIVE_DOUBLE, 1, c.shear_force);
  check_dataset(file, "contacts/force", H5T_NATIVE_DOUBLE, 3, c.force);
  check_dataset(file, "contacts/point", H5T_NATIVE_DOUBLE, 3, c.point);
  check_dataset(file, "contacts/wall", H5T_NATIVE_INT32, 1, c.wall);
  const BondArrays& b = expected.bonds;
  check_dataset(file, "bonds/ends", H5T_NATIVE_DOUBLE, 3, b.ends);
  check_dataset(file, "bonds/normal_force", H5T_NATIVE_DOUBLE, 1, b.normal_force);
  check_dataset(file, "bonds/axial_strain", H5T_NATIVE_DOUBLE, 1, b.axial_strain);
  check_dataset(file, "bonds/broken", H5T_NATIVE_UINT8, 1, b.broken);
  check_dataset(file, "bonds/state", H5T_NATIVE_UINT8, 1, b.state);
  const WallArrays& w = expected.walls;
  check_dataset(file, "walls/corners", H5T_NATIVE_DOUBLE, 3, w.corners);
  check_dataset(file, "walls/wall", H5T_NATIVE_INT32, 1, w.wall);
  check_dataset(file, "walls/force", H5T_NATIVE_DOUBLE, 3, w.force);
  CHECK(H5Fclose(file) >= 0);
}

// Rank 0: the index lists exactly these (step, cells) grids, as `topology` with cell data.
void check_kind_index(const fs::path& xdmf, const std::string& topology,
                      const std::vector<std::pair<long, long>>& grids) {
  INFO("index " << xdmf);
  REQUIRE(fs::is_regular_file(xdmf));
  const std::string text = read_text(xdmf);
  const std::vector<std::string> steps = all_matches(text, "Grid Name=\"step_([0-9]+)\"");
  const std::vector<std::string> cells =
      all_matches(text, "TopologyType=\"" + topology + "\" NumberOfElements=\"([0-9]+)\"");
  std::vector<std::pair<long, long>> found;
  for (std::size_t g = 0; g < std::min(steps.size(), cells.size()); ++g)
    found.emplace_back(std::stol(steps[g]), std::stol(cells[g]));
  CHECK(steps.size() == cells.size());
  CHECK(found == grids);
  CHECK(all_matches(text, "Center=\"(Node)\"").empty());
  for (const std::string& item : all_matches(text, "<DataItem[^>]*>([^<]*)</DataItem>")) {
    INFO("data item " << item);
    CHECK(item.find('/') > item.find(':'));  // a bare file name, then the dataset path
  }
}

bool same_contents(const IndexedSnapshot& a, const IndexedSnapshot& b, int kind) {
  const auto k = static_cast<std::size_t>(kind);
  return a.contents[k].count == b.contents[k].count && a.contents[k].fields == b.contents[k].fields;
}

constexpr int kPebbleKind = static_cast<int>(SnapshotKind::kPebbles);
constexpr int kContactKind = static_cast<int>(SnapshotKind::kContacts);
constexpr int kBondKind = static_cast<int>(SnapshotKind::kBonds);
constexpr int kWallKind = static_cast<int>(SnapshotKind::kWalls);

}  // namespace

TEST_CASE("contacts, bonds and walls are written in rank order bit for bit, one index per kind",
          "[mpi][io][snapshot]") {
  const int size = world_size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    const fs::path dir = output_root() / "kinds";
    SnapshotWriter writer(MPI_COMM_WORLD, dir);
    writer.write(FrameArrays(world_rank(), size, 0).view(), 10, 0.5);
    writer.write(FrameArrays(world_rank(), size, 1).view(), 20, 1.0);

    const std::vector<IndexedSnapshot>& held = writer.snapshots();
    REQUIRE(held.size() == 2);
    CHECK(held[0].contents[kContactKind].count == kContactRecords);
    CHECK(held[1].contents[kBondKind].count == 0);
    CHECK(held[1].contents[kWallKind].count == kWallTriangles);
    CHECK(writer.xdmf_path(SnapshotKind::kContacts) == dir / "contacts.xdmf");
    if (world_rank() == 0) {
      for (int k = 0; k < 2; ++k) {
        check_snapshot_file(dir / held[k].entry.file, size, k, held[k].entry.step,
                            held[k].entry.time, true);
        check_kinds_in_file(dir / held[k].entry.file, size, k);
      }
      check_kind_index(dir / "contacts.xdmf", "Polyline", {{10, 7}, {20, 7}});
      check_kind_index(dir / "bonds.xdmf", "Polyline", {{10, 5}});  // no bonds at step 20
      check_kind_index(dir / "walls.xdmf", "Triangle", {{10, 4}, {20, 4}});
      check_index(writer.xdmf_path(), writer.entries(), 2);
      check_no_leftovers(dir);
    }
  }
}

TEST_CASE("a kind with no records in any snapshot has no index, and a stale one is removed",
          "[mpi][io][snapshot]") {
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    const fs::path dir = output_root() / "pebbles_only";
    if (world_rank() == 0) {
      fs::create_directories(dir);
      std::ofstream(dir / "bonds.xdmf") << "left by an earlier run\n";
    }
    MPI_Barrier(MPI_COMM_WORLD);
    SnapshotWriter writer(MPI_COMM_WORLD, dir);
    write_snapshot(writer, 0, 5, 0.1, true);
    if (world_rank() == 0) {
      CHECK(fs::is_regular_file(dir / "pebbles.xdmf"));
      for (const char* name : {"contacts.xdmf", "bonds.xdmf", "walls.xdmf"}) {
        INFO(name);
        CHECK_FALSE(fs::exists(dir / name));
      }
      const hid_t file = H5Fopen((dir / writer.file_name(5)).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      REQUIRE(file >= 0);
      CHECK(read_dataset<double>(file, "contacts/ends", H5T_NATIVE_DOUBLE).dims ==
            std::vector<hsize_t>{0, 3});
      CHECK(read_dataset<std::uint8_t>(file, "bonds/state", H5T_NATIVE_UINT8).dims ==
            std::vector<hsize_t>{0});
      CHECK(H5Fclose(file) >= 0);
      check_no_leftovers(dir);
    }
  }
}

TEST_CASE("a restarted writer reads what each adopted file holds of every kind",
          "[mpi][io][snapshot]") {
  const int size = world_size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    const fs::path dir = output_root() / "restart_kinds";
    std::vector<IndexedSnapshot> written;
    {
      SnapshotWriter first(MPI_COMM_WORLD, dir, "grid");
      first.write(FrameArrays(world_rank(), size, 0).view(), 100, 0.5);
      first.write(FrameArrays(world_rank(), size, 1).view(), 200, 1.0);
      written = first.snapshots();
    }
    if (world_rank() == 0) {  // make step 100 a file from before contacts, bonds and walls
      const hid_t file = H5Fopen((dir / "grid_000000100.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      REQUIRE(file >= 0);
      for (const char* group : {"contacts", "bonds", "walls"})
        CHECK(H5Ldelete(file, group, H5P_DEFAULT) >= 0);
      CHECK(H5Fclose(file) >= 0);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    SnapshotWriter resumed(MPI_COMM_WORLD, dir, "grid");
    resumed.adopt_existing({written[1].entry, written[0].entry});
    const std::vector<IndexedSnapshot> adopted = resumed.snapshots();
    REQUIRE(adopted.size() == 2);
    CHECK(same_contents(adopted[0], written[0], kPebbleKind));
    for (const int kind : {kContactKind, kBondKind, kWallKind}) {
      INFO("kind " << kind);
      CHECK(adopted[0].contents[static_cast<std::size_t>(kind)].count == 0);
      CHECK(adopted[0].contents[static_cast<std::size_t>(kind)].fields == 0);
    }
    for (int kind = 0; kind < dem::io::kSnapshotKinds; ++kind)
      CHECK(same_contents(adopted[1], written[1], kind));

    resumed.write(FrameArrays(world_rank(), size, 0).view(), 300, 1.5);
    if (world_rank() == 0) {
      check_kind_index(dir / "grid_contacts.xdmf", "Polyline", {{200, 7}, {300, 7}});
      check_kind_index(dir / "grid_bonds.xdmf", "Polyline", {{300, 5}});
      check_kind_index(dir / "grid_walls.xdmf", "Triangle", {{200, 4}, {300, 4}});
      check_index(resumed.xdmf_path(), resumed.entries(), 3);
      check_no_leftovers(dir);
      const hid_t file = H5Fopen((dir / "grid_000000200.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      REQUIRE(file >= 0);
      CHECK(H5Ldelete(file, "contacts/force", H5P_DEFAULT) >= 0);
      CHECK(H5Fclose(file) >= 0);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    SnapshotWriter wrong(MPI_COMM_WORLD, dir, "grid");
    CHECK_THROWS_WITH(wrong.adopt_existing({written[1].entry}),
                      Catch::Contains("has no dataset /contacts/force"));
    CHECK(wrong.entries().empty());
  }
}

TEST_CASE("inconsistent contact or bond arrays on one rank make every rank throw before writing",
          "[mpi][io][snapshot]") {
  const int size = world_size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    const fs::path dir = output_root() / "bad_kinds";
    SnapshotWriter writer(MPI_COMM_WORLD, dir);
    FrameArrays contacts_off(world_rank(), size, 0);
    if (world_rank() == size - 1) contacts_off.contacts.force.push_back(1.0);
    CHECK_THROWS_AS(writer.write(contacts_off.view(), 1, 0.0), dem::core::InvariantError);
    FrameArrays bonds_off(world_rank(), size, 0);
    if (world_rank() == 0) bonds_off.bonds.broken.push_back(1);
    CHECK_THROWS_AS(writer.write(bonds_off.view(), 2, 0.0), dem::core::InvariantError);
    CHECK(writer.entries().empty());
    if (world_rank() == 0) CHECK(fs::is_empty(dir));
  }
}

void mpi_test_before_session() {
  if (world_rank() == 0) {
    fs::remove_all(output_root());
    fs::create_directories(output_root());
  }
  MPI_Barrier(MPI_COMM_WORLD);
}
