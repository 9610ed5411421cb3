// write_checkpoint and latest_checkpoint (io/checkpoint.hpp).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>
#include <type_traits>
#include <utility>

#include "dem_version.hpp"
#include "io/checkpoint.hpp"
#include "io/checkpoint_records.hpp"
#include "io/hdf5_util.hpp"
#include "parallel/body_record.hpp"
#include "parallel/record_exchange.hpp"

namespace dem::io {

namespace fs = std::filesystem;
using core::str;
using h5::Handle;
using h5::Slab;
using h5::Type;

namespace {

constexpr const char* kPrefix = "checkpoint_";

std::string checkpoint_name(std::int64_t step) {
  std::ostringstream name;
  name << kPrefix << std::setw(12) << std::setfill('0') << step << ".h5";
  return name.str();
}

std::string joined_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (std::size_t k = 0; k < lines.size(); ++k) text += (k ? "\n" : "") + lines[k];
  return text;
}

// Sorts records by `less` through an index (records may be a few hundred bytes each).
template <typename R, typename Less>
void sort_in_place(std::vector<R>& records, Less less) {
  if (std::is_sorted(records.begin(), records.end(), less)) return;
  std::vector<std::uint32_t> order(records.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return less(records[a], records[b]); });
  // Apply the permutation in place, cycle by cycle (no second array of records).
  for (std::size_t start = 0; start < order.size(); ++start) {
    if (order[start] == start) continue;
    R held = records[start];
    std::size_t at = start;
    for (std::size_t from = order[at]; from != start; from = order[at]) {
      records[at] = records[from];
      order[at] = static_cast<std::uint32_t>(at);
      at = from;
    }
    records[at] = held;
    order[at] = static_cast<std::uint32_t>(at);
  }
}

// The rank that writes a global id: rank r writes gids in [r (g+1) / P, (r+1) (g+1) / P) for the
// largest gid g, so the file is sorted by gid whatever the rank count.
struct WriterOf {
  std::int64_t gid_max = 0;
  int size = 1;
  int operator()(std::int64_t gid) const {
    return static_cast<int>(static_cast<__int128>(gid) * size /
                            (static_cast<__int128>(gid_max) + 1));
  }
};

// Sources: this rank's records of one kind in file order, made from the state on the fly (no
// array of records: on a VM a fresh page costs more than making a record twice). Each has Record,
// less(a, b) and visit(f), which calls f(gid, make) for each record in increasing order: gid
// decides its writer, make() makes it (only where it is needed).

template <typename R>
bool by_keys(const R& a, const R& b) {
  return a.key1 != b.key1 ? a.key1 < b.key1 : a.key2 < b.key2;
}

// Owned bodies in gid order (one index array).
class BodySource {
 public:
  using Record = par::BodyRecord;
  explicit BodySource(const core::BodyStore& bodies) : bodies_(bodies), order_(bodies.n_owned) {
    for (std::size_t b = 0; b < order_.size(); ++b) order_[b] = static_cast<std::uint32_t>(b);
    const auto& gid = bodies.gid;
    std::sort(order_.begin(), order_.end(),
              [&](std::uint32_t a, std::uint32_t b) { return gid[a] < gid[b]; });
  }
  template <typename F>
  void visit(F&& f) const {
    for (const std::uint32_t b : order_)
      f(bodies_.gid[b], [&] { return par::pack_body(bodies_, b); });
  }
  static bool less(const Record& a, const Record& b) { return a.gid < b.gid; }
  // The owned bodies in gid order.
  const std::vector<std::uint32_t>& order() const { return order_; }

 private:
  const core::BodyStore& bodies_;
  std::vector<std::uint32_t> order_;
};

// Pebbles of owned bodies and their positions at the last rebuild: body by body in gid order,
// each body's pebbles in index order (their keys, gid << 16 | index, increase so).
class PebbleSource {
 public:
  using Record = PebbleReferenceRecord;
  PebbleSource(const core::State& s, const std::vector<std::uint32_t>& body_order)
      : pebbles_(s.pebbles), x_(s.pebble_x_rebuild), body_order_(body_order) {}
  template <typename F>
  void visit(F&& f) const {
    for (const std::uint32_t b : body_order_)
      for (int i = pebbles_.body_first[b]; i < pebbles_.body_first[b + 1]; ++i)
        f(pebbles_.key[i] >> 16, [&] {
          Record r{pebbles_.key[i], {}};
          put(r.x, x_[i]);
          return r;
        });
  }
  static bool less(const Record& a, const Record& b) { return a.key < b.key; }

 private:
  const core::PebbleStore& pebbles_;
  const std::vector<core::Vec3>& x_;
  const std::vector<std::uint32_t>& body_order_;
};

// Records of pebble pairs (key1 < key2), sorted by keys. A pair or bond spanning two ranks is
// held on both: the owner of its side-1 body writes it.
template <typename R>
class PairSource {
 public:
  using Record = R;
  explicit PairSource(const core::State& s) : s_(s) {}
  static bool less(const R& a, const R& b) { return by_keys(a, b); }

 protected:
  bool owned(int pebble) const { return core::of_owned_body(s_.pebbles, pebble, s_.bodies.n_owned); }
  const core::State& s_;
};

// Touching pairs in key order (pebbles by key, partners by key: the pair list's CSR order).
class ContactSource : public PairSource<ContactRecord> {
 public:
  using PairSource::PairSource;
  template <typename F>
  void visit(F&& f) const {
    const core::PairList& pl = s_.pairs;
    const core::PebbleStore& pb = s_.pebbles;
    for (const int i : pl.key_order) {
      if (!owned(i)) continue;
      for (int p = pl.first[i]; p < pl.first[i + 1]; ++p)
        if (pl.touching[p])
          f(pb.key[i] >> 16, [&] {
            return to_record(core::KeyedHistory{pb.key[i], pb.key[pl.partner[p]], pl.full_history(p)});
          });
    }
  }
};

// Bonds, in the bond list's (key) order.
class BondSource : public PairSource<BondRecord> {
 public:
  using PairSource::PairSource;
  template <typename F>
  void visit(F&& f) const {
    const core::BondList& bl = s_.bonds;
    for (std::size_t k = 0; k < bl.size(); ++k)
      if (owned(bl.pebble1[k])) f(bl.bonds[k].key1 >> 16, [&] { return to_record(bl.bonds[k]); });
  }
};

// Wall contacts (few: the pebbles at walls), kept as sorted records.
class WallContactSource {
 public:
  using Record = WallContactRecord;
  explicit WallContactSource(const core::State& s) {
    for (const core::KeyedWallHistory& h : core::save_wall_histories(s.wall_contacts, s.pebbles))
      records_.push_back(to_record(h));
    sort_in_place(records_, less);
  }
  template <typename F>
  void visit(F&& f) const {
    for (const Record& r : records_) f(r.pebble_key >> 16, [&] { return r; });
  }
  static bool less(const Record& a, const Record& b) {
    return a.pebble_key != b.pebble_key ? a.pebble_key < b.pebble_key : a.wall < b.wall;
  }

 private:
  std::vector<Record> records_;
};

// What this rank writes of a kind: records of its source that it keeps (counted) and the
// records other ranks sent it (sorted).
template <typename R>
struct Routed {
  std::int64_t kept = 0;
  std::vector<R> received;
};

// The source's records that another rank writes go there (one MPI_Alltoallv). On one rank
// nothing moves.
template <typename Source>
Routed<typename Source::Record> route(MPI_Comm comm, int rank, const WriterOf& writer_of,
                                      const Source& source) {
  using R = typename Source::Record;
  const int size = writer_of.size;
  std::vector<int> send_count(size, 0), recv_count(size, 0), send_at(size, 0), recv_at(size, 0);
  source.visit([&](std::int64_t gid, auto) { ++send_count[writer_of(gid)]; });
  Routed<R> routed{std::exchange(send_count[rank], 0), {}};
  if (size == 1) return routed;
  h5::mpi_ok(MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, comm),
             "MPI_Alltoall (checkpoint record counts)");
  std::int64_t sent = 0, received = 0;
  for (int r = 0; r < size; ++r) {
    send_at[r] = static_cast<int>(sent);
    recv_at[r] = static_cast<int>(received);
    sent += send_count[r];
    received += recv_count[r];
  }
  DEM_CHECK(received <= INT32_MAX && sent <= INT32_MAX,
            "checkpoint: more than 2^31 records to route on one rank");
  std::vector<R> send(static_cast<std::size_t>(sent));
  std::vector<int> next = send_at;
  source.visit([&](std::int64_t gid, auto make) {
    const int to = writer_of(gid);
    if (to != rank) send[next[to]++] = make();
  });
  MPI_Datatype type = MPI_DATATYPE_NULL;
  h5::mpi_ok(MPI_Type_contiguous(static_cast<int>(sizeof(R)), MPI_BYTE, &type),
             "MPI_Type_contiguous");
  h5::mpi_ok(MPI_Type_commit(&type), "MPI_Type_commit");
  routed.received.resize(static_cast<std::size_t>(received));
  const int rc =
      MPI_Alltoallv(send.data(), send_count.data(), send_at.data(), type, routed.received.data(),
                    recv_count.data(), recv_at.data(), type, comm);
  MPI_Type_free(&type);
  h5::mpi_ok(rc, "MPI_Alltoallv (checkpoint records)");
  send = {};
  sort_in_place(routed.received, Source::less);
  return routed;
}

// A source made of given sorted records (the replicated bond-break log, on rank 0).
template <typename R, bool (*Less)(const R&, const R&)>
class GivenSource {
 public:
  using Record = R;
  explicit GivenSource(std::vector<R> records) : records_(std::move(records)) {}
  template <typename F>
  void visit(F&& f) const {
    for (const R& r : records_) f(std::int64_t{0}, [&] { return r; });
  }
  static bool less(const R& a, const R& b) { return Less(a, b); }
  std::int64_t size() const { return static_cast<std::int64_t>(records_.size()); }

 private:
  std::vector<R> records_;
};

template <typename T>
constexpr Type h5_type() {
  if constexpr (std::is_same_v<T, double>)
    return Type::kFloat64;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return Type::kInt64;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return Type::kInt32;
  else {
    static_assert(std::is_same_v<T, std::uint8_t>, "no HDF5 type for this column");
    return Type::kUint8;
  }
}

// One dataset of a record kind: fill(records, n, out) writes width values per record.
template <typename R>
struct Column {
  const char* name;
  Type type;
  int width;
  std::size_t value_bytes;
  std::function<void(const R* records, std::size_t n, void* out)> fill;
};

template <typename T, typename R, typename Get>
Column<R> column(const char* name, int width, Get get) {
  return {name, h5_type<T>(), width, sizeof(T),
          [get, width](const R* records, std::size_t n, void* out) {
            T* values = static_cast<T*>(out);
            for (std::size_t i = 0; i < n; ++i) get(records[i], values + i * width);
          }};
}

// Columns of record members: a scalar, an array (one row of N), a 2-D array (one row of N × M).
template <typename R, typename T>
Column<R> field(const char* name, T R::*member) {
  return column<T, R>(name, 1, [member](const R& r, T* o) { *o = r.*member; });
}
template <typename R, typename T, std::size_t N>
Column<R> field(const char* name, T (R::*member)[N]) {
  return column<T, R>(name, N, [member](const R& r, T* o) { std::copy_n(r.*member, N, o); });
}
template <typename R, typename T, std::size_t N, std::size_t M>
Column<R> field(const char* name, T (R::*member)[N][M]) {
  return column<T, R>(name, N * M,
                      [member](const R& r, T* o) { std::copy_n(&(r.*member)[0][0], N * M, o); });
}

// Rows of records go through a chunk of about this many bytes, then column by column into a
// buffer of one column's chunk: both stay in the cache and are reused for the whole file.
constexpr std::size_t kChunkBytes = 4 << 20;

// Writes the group `name`: this rank's slab is the source's records that this rank writes merged
// (by key) with the ones it received. Datasets are created together; the rows then go chunk by
// chunk with independent writes (a rank writes its own contiguous slab: no collective buffering).
template <typename Source>
void write_group(MPI_Comm comm, int rank, hid_t file, hid_t independent, const char* name,
                 const std::vector<Column<typename Source::Record>>& columns, const Source& source,
                 const WriterOf& writer_of, const Routed<typename Source::Record>& routed,
                 std::vector<double>& column_buffer) {
  using R = typename Source::Record;
  const std::vector<R>& received = routed.received;
  const Slab slab = h5::find_slab(comm, routed.kept + static_cast<std::int64_t>(received.size()));
  Handle group(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               str("H5Gcreate2 ", name));
  std::deque<h5::RowDataset> datasets;  // HDF5 handles do not move
  std::size_t widest = 1;
  for (const Column<R>& c : columns) {
    datasets.emplace_back(group.get(), c.name, c.type, c.width, slab.total);
    widest = std::max(widest, c.width * c.value_bytes);
  }
  const std::size_t chunk_rows = std::max<std::size_t>(1, kChunkBytes / sizeof(R));
  column_buffer.resize(std::max(column_buffer.size(), chunk_rows * widest / sizeof(double) + 1));
  std::vector<R> chunk;
  chunk.reserve(chunk_rows);
  std::int64_t row = slab.offset;
  R previous{};  // the last row of the chunks written
  bool flushed = false;
  const auto flush = [&] {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      columns[c].fill(chunk.data(), chunk.size(), column_buffer.data());
      datasets[c].write(independent, row, static_cast<std::int64_t>(chunk.size()),
                        column_buffer.data());
    }
    row += static_cast<std::int64_t>(chunk.size());
    previous = chunk.back();
    flushed = true;
    chunk.clear();
  };
  const auto emit = [&](const R& r) {
    // The file must be sorted: a source out of order is a bug, not a bad file to write.
    const R* before = chunk.empty() ? (flushed ? &previous : nullptr) : &chunk.back();
    DEM_CHECK(before == nullptr || Source::less(*before, r), "checkpoint: ", name,
              " records out of order");
    chunk.push_back(r);
    if (chunk.size() == chunk_rows) flush();
  };
  auto next = received.begin();
  source.visit([&](std::int64_t gid, auto make) {
    if (writer_of(gid) != rank) return;
    const R r = make();
    for (; next != received.end() && Source::less(*next, r); ++next) emit(*next);
    emit(r);
  });
  for (; next != received.end(); ++next) emit(*next);
  if (!chunk.empty()) flush();
  DEM_CHECK(row == slab.offset + slab.local, "checkpoint: ", name, " slab miscounted");
  for (h5::RowDataset& d : datasets) d.close();
  group.close(str("H5Gclose ", name));
}

// Routes a source's records to their writers and writes its group.
template <typename Source>
void route_and_write(MPI_Comm comm, int rank, hid_t file, hid_t independent, const char* name,
                     const std::vector<Column<typename Source::Record>>& columns,
                     const Source& source, const WriterOf& writer_of,
                     std::vector<double>& column_buffer) {
  write_group(comm, rank, file, independent, name, columns, source, writer_of,
              route(comm, rank, writer_of, source), column_buffer);
}

std::vector<Column<par::BodyRecord>> body_columns() {
  using R = par::BodyRecord;
  return {field("gid", &R::gid), field("x", &R::x), field("q", &R::q), field("v", &R::v),
          field("w", &R::w), field("angmom", &R::angmom), field("inertia", &R::inertia),
          field("f_applied", &R::f_applied), field("t_applied", &R::t_applied),
          field("mass", &R::mass), field("scale", &R::scale), field("template", &R::tmpl),
          field("material", &R::material), field("dof", &R::dof)};
}

std::vector<Column<PebbleReferenceRecord>> pebble_columns() {
  using R = PebbleReferenceRecord;
  return {field("key", &R::key), field("x", &R::x)};
}

std::vector<Column<ContactRecord>> contact_columns() {
  using R = ContactRecord;
  return {field("key1", &R::key1), field("key2", &R::key2), field("fs", &R::fs),
          field("fn", &R::fn), field("flags", &R::flags)};
}

std::vector<Column<WallContactRecord>> wall_contact_columns() {
  using R = WallContactRecord;
  return {field("pebble_key", &R::pebble_key), field("wall", &R::wall),
          field("n_touch", &R::n_touch), field("fs", &R::fs), field("fn", &R::fn),
          field("normal", &R::normal), field("flags", &R::flags)};
}

std::vector<Column<BondRecord>> bond_columns() {
  using R = BondRecord;
  return {field("key1", &R::key1), field("key2", &R::key2), field("model", &R::model),
          field("state", &R::state), field("fs", &R::fs), field("mb", &R::mb),
          field("normal", &R::normal), field("fn", &R::fn), field("mt", &R::mt)};
}

std::vector<Column<BondBreakRecord>> bond_break_columns() {
  using R = BondBreakRecord;
  return {field("time", &R::time), field("key1", &R::key1), field("key2", &R::key2),
          field("mode", &R::mode), field("sigma", &R::sigma), field("tau", &R::tau),
          field("point", &R::point)};
}

bool break_order(const BondBreakRecord& a, const BondBreakRecord& b) {
  return a.time != b.time ? a.time < b.time : by_keys(a, b);
}

// The bond-break log (replicated: every rank holds its own breaks) gathered on rank 0, sorted.
std::vector<BondBreakRecord> gathered_breaks(MPI_Comm comm, const core::State& s) {
  int size = 1;
  h5::mpi_ok(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  std::vector<std::vector<BondBreakRecord>> out(size);
  for (const core::BondBreak& b : s.bond_breaks) out[0].push_back(to_record(b));
  std::int64_t bytes = 0, messages = 0;
  auto breaks = par::exchange(comm, MPI_COMM_NULL, {}, out, nullptr, &bytes, &messages);
  std::sort(breaks.begin(), breaks.end(), break_order);
  return breaks;
}

// Replicated values: rank 0 writes them, the others take part with empty selections.
template <typename T>
void write_replicated(MPI_Comm comm, int rank, hid_t group, hid_t xfer, const char* name, Type type,
                      int width, const std::vector<T>& values) {
  const std::int64_t rows = static_cast<std::int64_t>(values.size()) / width;
  const Slab slab = h5::find_slab(comm, rank == 0 ? rows : 0);
  h5::write_slab(group, xfer, name, type, width, rank == 0 ? values.data() : nullptr, slab);
}

void write_templates(MPI_Comm comm, int rank, hid_t file, hid_t xfer, const core::State& s) {
  Handle g(H5Gcreate2(file, "templates", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
           "H5Gcreate2 templates");
  std::vector<std::string> names;
  std::vector<std::int64_t> first{0};
  std::vector<double> pos, radius, volume, inertia, bounding;
  for (const core::ClumpTemplate& t : s.templates) {
    names.push_back(t.name);
    for (int k = 0; k < t.size(); ++k) {
      for (int c = 0; c < 3; ++c) pos.push_back(t.pebble_pos[k][c]);
      radius.push_back(t.pebble_radius[k]);
    }
    first.push_back(first.back() + t.size());
    volume.push_back(t.volume);
    for (int c = 0; c < 3; ++c) inertia.push_back(t.inertia[c]);
    bounding.push_back(t.bounding_radius);
  }
  h5::write_string_attribute(g.get(), "names", joined_lines(names));
  write_replicated(comm, rank, g.get(), xfer, "pebble_first", Type::kInt64, 1, first);
  write_replicated(comm, rank, g.get(), xfer, "pebble_pos", Type::kFloat64, 3, pos);
  write_replicated(comm, rank, g.get(), xfer, "pebble_radius", Type::kFloat64, 1, radius);
  write_replicated(comm, rank, g.get(), xfer, "volume", Type::kFloat64, 1, volume);
  write_replicated(comm, rank, g.get(), xfer, "inertia", Type::kFloat64, 3, inertia);
  write_replicated(comm, rank, g.get(), xfer, "bounding_radius", Type::kFloat64, 1, bounding);
  g.close("H5Gclose templates");
}

void write_walls(MPI_Comm comm, int rank, hid_t file, hid_t xfer, const core::State& s) {
  Handle g(H5Gcreate2(file, "walls", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
           "H5Gcreate2 walls");
  std::vector<std::string> names;
  std::vector<double> origin, velocity, origin_rb, force, torque, radius, radial, radius_rb, stiff,
      normal_force;
  auto add3 = [](std::vector<double>& v, const core::Vec3& x) {
    for (int c = 0; c < 3; ++c) v.push_back(x[c]);
  };
  for (const core::Wall& w : s.walls) {
    names.push_back(w.name);
    add3(origin, w.origin);
    add3(velocity, w.velocity);
    add3(origin_rb, w.origin_at_rebuild);
    add3(force, w.force);
    add3(torque, w.torque);
    radius.push_back(w.radius);
    radial.push_back(w.radial_velocity);
    radius_rb.push_back(w.radius_at_rebuild);
    stiff.push_back(w.contact_stiffness);
    normal_force.push_back(w.normal_force);
  }
  h5::write_string_attribute(g.get(), "names", joined_lines(names));
  write_replicated(comm, rank, g.get(), xfer, "origin", Type::kFloat64, 3, origin);
  write_replicated(comm, rank, g.get(), xfer, "velocity", Type::kFloat64, 3, velocity);
  write_replicated(comm, rank, g.get(), xfer, "origin_at_rebuild", Type::kFloat64, 3, origin_rb);
  write_replicated(comm, rank, g.get(), xfer, "force", Type::kFloat64, 3, force);
  write_replicated(comm, rank, g.get(), xfer, "torque", Type::kFloat64, 3, torque);
  write_replicated(comm, rank, g.get(), xfer, "radius", Type::kFloat64, 1, radius);
  write_replicated(comm, rank, g.get(), xfer, "radial_velocity", Type::kFloat64, 1, radial);
  write_replicated(comm, rank, g.get(), xfer, "radius_at_rebuild", Type::kFloat64, 1, radius_rb);
  write_replicated(comm, rank, g.get(), xfer, "contact_stiffness", Type::kFloat64, 1, stiff);
  write_replicated(comm, rank, g.get(), xfer, "normal_force", Type::kFloat64, 1, normal_force);
  g.close("H5Gclose walls");
}

std::vector<double> measures_row(const core::Measures& m) {
  return {static_cast<double>(m.bodies),
          static_cast<double>(m.contacts),
          static_cast<double>(m.wall_contacts),
          static_cast<double>(m.candidate_pairs),
          m.kinetic_energy,
          m.mean_unbalanced_force,
          m.mean_contact_force,
          m.max_contact_force,
          m.unbalanced_ratio,
          m.coordination,
          m.max_speed,
          m.imbalance};
}

void write_case(MPI_Comm comm, int rank, hid_t file, hid_t xfer, const CaseProgress& p) {
  Handle g(H5Gcreate2(file, "case", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
           "H5Gcreate2 case");
  h5::write_attribute(g.get(), "stage", Type::kInt64, &p.stage);
  h5::write_string_attribute(g.get(), "stage_name", p.stage_name);
  h5::write_attribute(g.get(), "stage_steps", Type::kInt64, &p.stage_steps);
  h5::write_attribute(g.get(), "stage_time", Type::kFloat64, &p.stage_time);
  h5::write_attribute(g.get(), "stage_wall_seconds", Type::kFloat64, &p.stage_wall_seconds);
  h5::write_attribute(g.get(), "wall_seconds", Type::kFloat64, &p.wall_seconds);
  h5::write_attribute(g.get(), "jobs", Type::kInt64, &p.jobs);

  std::vector<std::string> names, reasons;
  std::vector<std::int64_t> steps;
  std::vector<double> time, wall, measures, rms_speed;
  for (const CompletedStage& c : p.completed) {
    rms_speed.push_back(c.final.rms_speed);
    names.push_back(c.name);
    reasons.push_back(c.end_reason);
    steps.push_back(c.steps);
    time.push_back(c.time);
    wall.push_back(c.wall_seconds);
    const std::vector<double> row = measures_row(c.final);
    measures.insert(measures.end(), row.begin(), row.end());
  }
  h5::write_string_attribute(g.get(), "completed_names", joined_lines(names));
  h5::write_string_attribute(g.get(), "completed_end_reasons", joined_lines(reasons));
  write_replicated(comm, rank, g.get(), xfer, "completed_steps", Type::kInt64, 1, steps);
  write_replicated(comm, rank, g.get(), xfer, "completed_time", Type::kFloat64, 1, time);
  write_replicated(comm, rank, g.get(), xfer, "completed_wall_seconds", Type::kFloat64, 1, wall);
  write_replicated(comm, rank, g.get(), xfer, "completed_measures", Type::kFloat64, 12, measures);
  write_replicated(comm, rank, g.get(), xfer, "completed_rms_speed", Type::kFloat64, 1, rms_speed);
  if (!p.stage_rest_mark.empty())
    write_replicated(comm, rank, g.get(), xfer, "stage_rest_mark", Type::kFloat64, 4, p.stage_rest_mark);

  std::vector<std::int64_t> sel_first{0}, sel_gid;
  for (const auto& gids : p.selection_gids) {
    sel_gid.insert(sel_gid.end(), gids.begin(), gids.end());
    sel_first.push_back(static_cast<std::int64_t>(sel_gid.size()));
  }
  h5::write_string_attribute(g.get(), "selection_names", joined_lines(p.selection_names));
  write_replicated(comm, rank, g.get(), xfer, "selection_first", Type::kInt64, 1, sel_first);
  write_replicated(comm, rank, g.get(), xfer, "selection_gid", Type::kInt64, 1, sel_gid);
  const std::int64_t cols =
      p.report_rows.empty() ? 0 : static_cast<std::int64_t>(p.report_rows.front().size());
  std::vector<double> rows;
  for (const auto& row : p.report_rows) {
    DEM_CHECK(static_cast<std::int64_t>(row.size()) == cols, "report row of ", row.size(),
              " values for ", cols, " columns");
    rows.insert(rows.end(), row.begin(), row.end());
  }
  h5::write_attribute(g.get(), "report_columns", Type::kInt64, &cols);
  h5::write_string_attribute(g.get(), "report_events", p.report_events);
  write_replicated(comm, rank, g.get(), xfer, "report_rows", Type::kFloat64,
                   std::max<std::int64_t>(cols, 1), rows);
  write_replicated(comm, rank, g.get(), xfer, "report_reference", Type::kFloat64, 8,
                   p.report_reference);
  write_replicated(comm, rank, g.get(), xfer, "travel_from", Type::kFloat64, 4, p.travel_from);

  std::vector<std::string> files;
  std::vector<std::int64_t> snap_step;
  std::vector<double> snap_time;
  for (const SnapshotEntry& e : p.snapshots) {
    files.push_back(e.file);
    snap_step.push_back(e.step);
    snap_time.push_back(e.time);
  }
  h5::write_string_attribute(g.get(), "snapshot_files", joined_lines(files));
  write_replicated(comm, rank, g.get(), xfer, "snapshot_step", Type::kInt64, 1, snap_step);
  write_replicated(comm, rank, g.get(), xfer, "snapshot_time", Type::kFloat64, 1, snap_time);
  g.close("H5Gclose case");
}

void write_root_attributes(MPI_Comm comm, hid_t f, const core::State& s, const CaseProgress& p) {
  int size = 1;
  h5::mpi_ok(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  const std::int64_t schema = kCheckpointSchema, ranks = size, step = s.step, rebuilds = s.rebuilds;
  h5::write_string_attribute(f, "format", kCheckpointFormat);
  h5::write_attribute(f, "schema_version", Type::kInt64, &schema);
  h5::write_string_attribute(f, "code_version", DEM_CODE_VERSION);
  h5::write_string_attribute(f, "case_name", p.case_name);
  h5::write_string_attribute(f, "config_hash", p.config_hash);
  h5::write_attribute(f, "step", Type::kInt64, &step);
  h5::write_attribute(f, "time", Type::kFloat64, &s.time);
  h5::write_attribute(f, "dt", Type::kFloat64, &s.dt);
  h5::write_attribute(f, "dt_prev", Type::kFloat64, &s.dt_prev);
  h5::write_attribute(f, "dt_critical", Type::kFloat64, &s.dt_critical);
  h5::write_attribute(f, "rebuilds", Type::kInt64, &rebuilds);
  h5::write_attribute(f, "ranks", Type::kInt64, &ranks);
}

// Records go kind by kind (route, then write), so the buffers of one kind are freed (and kept
// by the allocator, warm) before the next.
void write_file(MPI_Comm comm, int rank, const fs::path& path, const core::State& s,
                const CaseProgress& p) {
  WriterOf writer_of;
  h5::mpi_ok(MPI_Comm_size(comm, &writer_of.size), "MPI_Comm_size");
  const core::BodyStore& bd = s.bodies;
  for (std::size_t b = 0; b < bd.n_owned; ++b)
    writer_of.gid_max = std::max(writer_of.gid_max, bd.gid[b]);
  h5::mpi_ok(MPI_Allreduce(MPI_IN_PLACE, &writer_of.gid_max, 1, MPI_INT64_T, MPI_MAX, comm),
             "MPI_Allreduce");
  using BreakSource = GivenSource<BondBreakRecord, break_order>;
  const BreakSource breaks(gathered_breaks(comm, s));

  h5::ParallelFile file(comm, path.string());
  const hid_t f = file.get();
  const hid_t x = file.transfer();
  const hid_t in = file.independent();
  write_root_attributes(comm, f, s, p);

  std::vector<double> column_buffer;  // one column chunk, for the whole file
  {
    const BodySource bodies(bd);
    route_and_write(comm, rank, f, in, "bodies", body_columns(), bodies, writer_of, column_buffer);
    route_and_write(comm, rank, f, in, "pebble_reference", pebble_columns(),
                    PebbleSource(s, bodies.order()), writer_of, column_buffer);
  }
  route_and_write(comm, rank, f, in, "contacts", contact_columns(), ContactSource(s), writer_of,
                  column_buffer);
  route_and_write(comm, rank, f, in, "wall_contacts", wall_contact_columns(), WallContactSource(s),
                  writer_of, column_buffer);
  route_and_write(comm, rank, f, in, "bonds", bond_columns(), BondSource(s), writer_of,
                  column_buffer);
  // Rank 0 holds them all and writes them (the writer of gid 0 among one).
  write_group(comm, rank, f, in, "bond_breaks", bond_break_columns(), breaks, WriterOf{},
              Routed<BondBreakRecord>{breaks.size(), {}}, column_buffer);
  write_templates(comm, rank, f, x, s);
  write_walls(comm, rank, f, x, s);
  write_case(comm, rank, f, x, p);

  const std::int64_t complete = 1;  // last: a file without it was cut short
  h5::write_attribute(f, "complete", Type::kInt64, &complete);
  file.close();
}

// Flushes a file (or folder) to the disk: a checkpoint must be on disk before `latest` names it.
void sync_to_disk(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(str("fsync ", path.string(), " failed"));
  }
  ::close(fd);
}

// Rank 0: `latest` names the new file; checkpoints older than the newest `keep` go.
void publish(const fs::path& dir, const fs::path& partial, const std::string& name, int keep) {
  sync_to_disk(partial);
  fs::rename(partial, dir / name);
  const fs::path tmp = dir / "latest.tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << name << '\n';
    out.flush();
    if (!out) throw std::runtime_error(str("cannot write ", tmp.string()));
  }
  fs::rename(tmp, dir / "latest");
  sync_to_disk(dir);  // the renames
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(kPrefix, 0) == 0 && e.path().extension() == ".h5") names.push_back(n);
    // A .partial left by a run that was killed while writing is never complete: remove it.
    if (n.rfind(kPrefix, 0) == 0 && n.size() > 8 && n.ends_with(".partial") && e.path() != partial)
      fs::remove(e.path());
  }
  std::sort(names.begin(), names.end());  // zero-padded steps: by step
  for (std::size_t k = 0; k + keep < names.size(); ++k)
    if (names[k] != name) fs::remove(dir / names[k]);
}

}  // namespace

CheckpointWritten write_checkpoint(MPI_Comm comm, const core::State& state,
                                   const CaseProgress& progress, const fs::path& dir, int keep) {
  const auto start = std::chrono::steady_clock::now();
  int rank = 0;
  h5::mpi_ok(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  DEM_CHECK(keep >= 1, "write_checkpoint: keep = ", keep);
  h5::run_on_root(comm, rank, [&] { fs::create_directories(dir); });
  const std::string name = checkpoint_name(state.step);
  const fs::path partial = dir / (name + ".partial");
  write_file(comm, rank, partial, state, progress);
  h5::mpi_ok(MPI_Barrier(comm), "MPI_Barrier");  // every rank has closed the file
  CheckpointWritten written{dir / name, 0, 0.0};
  h5::run_on_root(comm, rank, [&] {
    publish(dir, partial, name, keep);
    written.bytes = static_cast<std::int64_t>(fs::file_size(written.path));
  });
  h5::mpi_ok(MPI_Bcast(&written.bytes, 1, MPI_INT64_T, 0, comm), "MPI_Bcast");
  written.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return written;
}

fs::path latest_checkpoint(const fs::path& dir) {
  const fs::path latest = dir / "latest";
  std::ifstream in(latest);
  std::string name;
  if (!in || !std::getline(in, name) || name.empty())
    throw core::InputError(str("--restart latest: no checkpoint in ", dir.string(), " (",
                               latest.string(),
                               " is missing or empty); run without --restart to start afresh"));
  return dir / name;
}

}  // namespace dem::io
