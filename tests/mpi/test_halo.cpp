// MPI test of par::MpiHalo on 1, 2 or 3 ranks (mpirun -np N), on a random gas of spheres that
// every rank builds whole (gids 1..N, values from counter-based streams keyed by the gid), as the
// real code does:
//   - migration: after the first migrate (which keeps only the owned) and after later ones (the
//     bodies scattered over and beyond the box, jittered across block boundaries, crowded into one
//     corner so that ranks own nothing): every gid owned exactly once, by rank_of(x), its record
//     (pose, velocities, mass, inertia, scale, template, material, dofs) intact;
//   - contact and wall histories of leaving bodies arrive at the new owners, once, bit for bit;
//   - exchange_ghosts: the ghosts of a rank are exactly the bodies owned elsewhere within reach of
//     one of its blocks (brute force), which includes every body within reach of one of its own
//     bodies; no duplicates, none owned here, records equal the owners';
//   - update_ghosts: after the owners move (less than skin/2) the ghosts equal them bit for bit;
//   - all of the above also with dynamic rebalancing (the partition changes inside migrate);
//   - full dynamics (core::advance, 2000 steps of the gas settling under gravity in a box of plane
//     walls) on METIS and slab partitions, with and without rebalancing: the state hash equals that
//     of the same gas run on one process with SingleRankHalo, at every checkpoint, and so do the
//     contact counts, the kinetic energy, the rebuild count and the critical time step;
//   - a gas in one corner of a slab partition, where a rank owns nothing (and on 2 ranks holds only
//     ghosts): no hang, the same hash.
// Failures are reduced over the ranks so every rank exits with the same code; CHECK (not REQUIRE)
// between collectives.
#include <mpi.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <catch2/catch.hpp>

#include "mpi_test_main.hpp"
#include <cstring>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "core/advance.hpp"
#include "core/counter_rng.hpp"
#include "core/measures.hpp"
#include "core/state.hpp"
#include "parallel/block_partition.hpp"
#include "parallel/mpi_collectives.hpp"
#include "parallel/mpi_halo.hpp"
#include "parallel/single_rank_halo.hpp"

namespace {

using dem::testing::world_rank;
using dem::testing::world_size;
using dem::testing::same_on_every_rank;

using namespace dem;
using core::Gid;
using core::KeyedHistory;
using core::KeyedWallHistory;
using core::Quat;
using core::Vec3;
using par::BlockGrid;
using par::BlockPartition;

// ---------------------------------------------------------------------------------------------
// The gas: spheres on a jittered lattice (no overlaps), radii in [0.8, 1.2] kR0, random velocity,
// spin and orientation. Everything is a pure function of the gid.

constexpr std::uint64_t kSeed = 0x5eed4a10;
constexpr double kR0 = 1e-3;        // mean radius (m)
constexpr double kSpacing = 3e-3;   // lattice spacing: > 2 x 1.2 kR0 + 2 x kJitter
constexpr double kJitter = 0.2e-3;  // lattice jitter per axis, at most
constexpr double kWallMargin = 0.5e-3;
constexpr double kSkin = 0.3e-3;
constexpr double kDensity = 2650.0;
constexpr double kSpeed = 1.0;       // m/s, std dev per component
constexpr double kSpin = 100.0;      // rad/s, std dev per component
constexpr double kDt = 4e-6;         // fixed step, well below the critical estimate (checked)
constexpr double kGravity = 1000.0;  // m/s^2 (the dynamics tests): the gas settles into a bed

struct Lattice {
  const char* name;
  int nx, ny, nz;
  int count() const { return nx * ny * nz; }
  Vec3 extent() const { return kSpacing * Vec3(nx, ny, nz); }
};

constexpr Lattice kGas{"gas", 15, 15, 14};            // 3150 bodies
constexpr Lattice kCornerGas{"corner gas", 6, 6, 6};  // 216 bodies

double uniform(std::uint64_t purpose, Gid g, std::uint64_t counter) {
  return core::counter_uniform(kSeed, purpose, static_cast<std::uint64_t>(g), counter);
}
double normal(std::uint64_t purpose, Gid g, std::uint64_t counter) {
  return core::counter_normal(kSeed, purpose, static_cast<std::uint64_t>(g), counter);
}

double radius_of(Gid g) { return kR0 * (0.8 + 0.4 * uniform(core::kPurposePacking, g, 0)); }
double mass_of(Gid g) {
  const double r = radius_of(g);
  return kDensity * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}
Vec3 inertia_of(Gid g) { return Vec3::Constant(0.4 * mass_of(g) * radius_of(g) * radius_of(g)); }

Vec3 lattice_position(const Lattice& lat, Gid g) {
  const int idx = static_cast<int>(g - 1);
  const int i = idx % lat.nx, j = (idx / lat.nx) % lat.ny, k = idx / (lat.nx * lat.ny);
  Vec3 x = kSpacing * Vec3(i + 0.5, j + 0.5, k + 0.5);
  for (int c = 0; c < 3; ++c) x[c] += (2.0 * uniform(core::kPurposeJitter, g, c) - 1.0) * kJitter;
  return x;
}

// Velocity, spin and orientation after `k` ghost updates of the migration test (k = 0: initial).
struct Motion {
  Vec3 v, w;
  Quat q;
};
Motion motion_of(Gid g, int k) {
  Motion m;
  const std::uint64_t c0 = 8 * static_cast<std::uint64_t>(k);
  for (int c = 0; c < 3; ++c) {
    m.v[c] = kSpeed * normal(core::kPurposeVelocity, g, c0 + c);
    m.w[c] = kSpin * normal(core::kPurposeVelocity, g, c0 + 3 + c);
  }
  m.q = Quat(normal(core::kPurposeOrientation, g, c0), normal(core::kPurposeOrientation, g, c0 + 1),
             normal(core::kPurposeOrientation, g, c0 + 2),
             normal(core::kPurposeOrientation, g, c0 + 3));
  m.q.normalize();
  return m;
}

// decorated: some bodies get fixed rotations and material 1, so that those fields are checked too
// (only for the tests that do not integrate).
core::State make_gas(const Lattice& lat, bool walls, bool decorated) {
  core::State s;
  core::Material solid;
  solid.name = "solid";
  solid.density = kDensity;
  solid.emod = 1e7;
  solid.kratio = 1.5;
  solid.friction = 0.4;
  solid.damp_normal = 0.1;
  core::Material wall = solid;
  wall.name = "wall";
  wall.is_wall = true;
  s.materials = {solid, wall};
  s.laws.build(s.materials, {});
  s.skin = kSkin;
  s.gravity = Vec3::Zero();
  s.dt_control.automatic = false;
  s.dt_control.fixed_dt = kDt;
  s.dt = kDt;
  for (Gid g = 1; g <= lat.count(); ++g) {
    const std::size_t b = s.bodies.append(g, lattice_position(lat, g), mass_of(g), inertia_of(g),
                                          radius_of(g), core::kSphereTemplate, 0);
    const Motion m = motion_of(g, 0);
    s.bodies.v[b] = m.v;
    s.bodies.w[b] = m.w;
    s.bodies.q[b] = m.q;
    if (decorated) {
      s.bodies.dof[b] = g % 5 == 0 ? core::kFixRotation : 0;
      s.bodies.material[b] = g % 3 == 0 ? 1 : 0;
    }
  }
  s.bodies.n_owned = s.bodies.size();
  if (walls) {
    s.gravity = Vec3(0.0, 0.0, -kGravity);
    const Vec3 lo = Vec3::Constant(-kWallMargin), hi = lat.extent() + Vec3::Constant(kWallMargin);
    for (int axis = 0; axis < 3; ++axis) {
      for (const int side : {0, 1}) {
        core::Wall w;
        w.name = "plane" + std::to_string(2 * axis + side);
        w.kind = core::WallKind::kPlane;
        w.material = 1;
        w.origin = side == 0 ? lo : hi;
        w.normal = Vec3::Zero();
        w.normal[axis] = side == 0 ? 1.0 : -1.0;
        w.mark_rebuild();
        s.walls.push_back(w);
      }
    }
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Body records gathered from every rank.

struct Rec {
  Gid gid = 0;
  std::int32_t rank = 0, tmpl = 0, material = 0, dof = 0;
  double x[3], q[4], v[3], w[3], inertia[3], mass, scale;
};

Rec record_of(const core::BodyStore& b, std::size_t i, int rank) {
  Rec r;
  std::memset(static_cast<void*>(&r), 0, sizeof r);
  r.gid = b.gid[i];
  r.rank = rank;
  r.tmpl = b.tmpl[i];
  r.material = b.material[i];
  r.dof = b.dof[i];
  for (int c = 0; c < 3; ++c) {
    r.x[c] = b.x[i][c];
    r.v[c] = b.v[i][c];
    r.w[c] = b.w[i][c];
    r.inertia[c] = b.inertia[i][c];
  }
  r.q[0] = b.q[i].w(), r.q[1] = b.q[i].x(), r.q[2] = b.q[i].y(), r.q[3] = b.q[i].z();
  r.mass = b.mass[i];
  r.scale = b.scale[i];
  return r;
}

bool same_bits(const double* a, const double* b, int n) {
  for (int k = 0; k < n; ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

bool same_motion(const Rec& a, const Rec& b) {  // what update_ghosts refreshes
  return same_bits(a.x, b.x, 3) && same_bits(a.q, b.q, 4) && same_bits(a.v, b.v, 3) &&
         same_bits(a.w, b.w, 3);
}

bool same_body(const Rec& a, const Rec& b) {  // everything but the rank
  return a.gid == b.gid && a.tmpl == b.tmpl && a.material == b.material && a.dof == b.dof &&
         same_motion(a, b) && same_bits(a.inertia, b.inertia, 3) &&
         same_bits(&a.mass, &b.mass, 1) &&
         same_bits(&a.scale, &b.scale, 1);
}

// Collective: the owned bodies of every rank, in rank order.
std::vector<Rec> allgather_owned(const core::State& s) {
  const int rank = world_rank(), size = world_size();
  std::vector<Rec> mine;
  for (std::size_t b = 0; b < s.bodies.n_owned; ++b) mine.push_back(record_of(s.bodies, b, rank));
  int bytes = static_cast<int>(mine.size() * sizeof(Rec));
  std::vector<int> counts(size), displs(size);
  MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < size; ++r) displs[r] = total, total += counts[r];
  std::vector<Rec> all(total / sizeof(Rec));
  MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE,
                 MPI_COMM_WORLD);
  return all;
}

// Indexed by gid (1..n); gid 0 marks a hole. Counts the gids seen more than once or out of range.
std::vector<Rec> by_gid(const std::vector<Rec>& all, Gid n, int* duplicates, int* out_of_range) {
  std::vector<Rec> table(n + 1);
  for (Rec& r : table) r.gid = 0;
  *duplicates = *out_of_range = 0;
  for (const Rec& r : all) {
    if (r.gid < 1 || r.gid > n) {
      ++*out_of_range;
    } else {
      if (table[r.gid].gid != 0) ++*duplicates;
      table[r.gid] = r;
    }
  }
  return table;
}

// Distance from x to a block, the outer blocks extending to infinity (positions outside the box
// belong to the nearest boundary block).
double distance_to_block(const BlockGrid& g, int block, const Vec3& x) {
  const auto c = g.cell(block);
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = g.lo[k] + c[k] * g.block_size[k], hi = lo + g.block_size[k];
    double e = 0.0;
    if (c[k] > 0 && x[k] < lo) e = lo - x[k];
    if (c[k] < g.dims[k] - 1 && x[k] > hi) e = x[k] - hi;
    d2 += e * e;
  }
  return std::sqrt(d2);
}

// ---------------------------------------------------------------------------------------------
// The migration scenario: positions per epoch, histories put in transit.

constexpr int kEpochs = 7;
constexpr double kJump = 3e-3;  // epoch 2: jitter of about one reach

Vec3 position_at(const Lattice& lat, Gid g, int epoch) {
  if (epoch == 0) return lattice_position(lat, g);
  const Vec3 ext = lat.extent();
  Vec3 u;
  for (int c = 0; c < 3; ++c) u[c] = uniform(core::kPurposeJitter, g, 100 + 16 * epoch + c);
  switch (epoch) {
    case 2:  // small moves across block boundaries
      return position_at(lat, g, 1) + kJump * (2.0 * u - Vec3::Ones());
    case 4:  // everything crowded into one corner: ranks own nothing
      return 0.12 * ext.cwiseProduct(u);
    default:  // scattered over the box and beyond it (clamped into boundary blocks)
      return -0.2 * ext + 1.4 * ext.cwiseProduct(u);
  }
}

// Owner positions after the ghost update of epoch e: within skin/2 of position_at(e).
Vec3 nudged_position(const Lattice& lat, Gid g, int epoch) {
  Vec3 d;
  for (int c = 0; c < 3; ++c)
    d[c] = (uniform(core::kPurposeJitter, g, 1000 + 4 * epoch + c) - 0.5) * 0.5 * kSkin;
  return position_at(lat, g, epoch) + d;  // |d| <= 0.433 skin
}

Rec expected_record(const Lattice& lat, Gid g, const Vec3& x, int motion_k) {
  core::BodyStore b;
  b.append(g, lattice_position(lat, g), mass_of(g), inertia_of(g), radius_of(g),
           core::kSphereTemplate, g % 3 == 0 ? 1 : 0);
  const Motion m = motion_of(g, motion_k);
  b.x[0] = x;
  b.v[0] = m.v;
  b.w[0] = m.w;
  b.q[0] = m.q;
  b.dof[0] = g % 5 == 0 ? core::kFixRotation : 0;
  return record_of(b, 0, -1);
}

std::int64_t key_of(Gid g, int pebble) { return (static_cast<std::int64_t>(g) << 16) | pebble; }

core::ContactHistory history_of(Gid g, int epoch, int kind) {
  core::ContactHistory h;
  const std::uint64_t c0 = 5000 + 64 * static_cast<std::uint64_t>(epoch) + 4 * kind;
  h.fs = Vec3(normal(core::kPurposeVelocity, g, c0), normal(core::kPurposeVelocity, g, c0 + 1),
              normal(core::kPurposeVelocity, g, c0 + 2));
  h.fn = uniform(core::kPurposeJitter, g, c0);
  h.flags = static_cast<unsigned char>((g + kind) % 4);
  return h;
}

bool same_history(const core::ContactHistory& a, const core::ContactHistory& b) {
  return same_bits(a.fs.data(), b.fs.data(), 3) && same_bits(&a.fn, &b.fn, 1) && a.flags == b.flags;
}

// Pair histories in transit, put there by the owner of g for every owned body g (as
// save_histories does for every listed pair), by kind: 1 (g, partner), 2 (partner2, g). An entry
// travels to the new owner of either body if that body leaves its rank. The pebble index of the
// keys makes every entry unique.
Gid partner_of(Gid g, Gid n) { return g % n + 1; }
Gid partner2_of(Gid g, Gid n) { return (g + 7) % n + 1; }

KeyedHistory pair_entry(Gid g, Gid n, int epoch, int kind) {
  if (kind == 1) return {key_of(g, 1), key_of(partner_of(g, n), 2), history_of(g, epoch, 1)};
  return {key_of(partner2_of(g, n), 3), key_of(g, 4), history_of(g, epoch, 2)};
}

KeyedWallHistory wall_entry(Gid g, int epoch) {
  KeyedWallHistory w{};
  w.pebble_key = key_of(g, 0);
  w.wall = static_cast<int>(g % 6);
  w.n_touch = static_cast<unsigned char>(1 + g % core::kMaxWallTouches);
  for (int k = 0; k < w.n_touch; ++k) {
    w.touch[k].h = history_of(g, epoch, 10 + k);
    w.touch[k].normal = Vec3(uniform(core::kPurposeOrientation, g, 9000 + k), 0.5, -0.25);
  }
  return w;
}

bool same_wall_history(const KeyedWallHistory& a, const KeyedWallHistory& b) {
  if (a.pebble_key != b.pebble_key || a.wall != b.wall || a.n_touch != b.n_touch) return false;
  for (int k = 0; k < a.n_touch && k < core::kMaxWallTouches; ++k)
    if (!same_history(a.touch[k].h, b.touch[k].h) ||
        !same_bits(a.touch[k].normal.data(), b.touch[k].normal.data(), 3))
      return false;
  return true;
}

bool key_less(const KeyedHistory& a, const KeyedHistory& b) {
  return a.key1 != b.key1 ? a.key1 < b.key1 : a.key2 < b.key2;
}

// ---------------------------------------------------------------------------------------------
// Checks after migrate and after exchange_ghosts / update_ghosts (collective).

void check_ownership(const core::State& s, const BlockPartition& partition, const Lattice& lat,
                     int epoch, const std::vector<Rec>& all) {
  const int rank = world_rank();
  const Gid n = lat.count();
  CHECK(s.bodies.n_owned == s.bodies.size());  // migrate leaves no ghosts
  CHECK(static_cast<Gid>(all.size()) == n);
  int duplicates = 0, out_of_range = 0;
  const std::vector<Rec> table = by_gid(all, n, &duplicates, &out_of_range);
  CHECK(duplicates == 0);
  CHECK(out_of_range == 0);
  int missing = 0;
  for (Gid g = 1; g <= n; ++g) missing += table[g].gid == 0;
  CHECK(missing == 0);
  if (rank == 0) {  // sorted gids == 1..N
    std::vector<Gid> gids;
    for (const Rec& r : all) gids.push_back(r.gid);
    std::sort(gids.begin(), gids.end());
    std::vector<Gid> expected(n);
    for (Gid g = 1; g <= n; ++g) expected[g - 1] = g;
    CHECK(gids == expected);
  }
  // This rank's bodies: owned by rank_of(x), records as generated (motion after `epoch` updates).
  int wrong_owner = 0, wrong_record = 0;
  Gid first_bad = 0;
  for (std::size_t b = 0; b < s.bodies.n_owned; ++b) {
    const Gid g = s.bodies.gid[b];
    if (partition.rank_of(s.bodies.x[b]) != rank) ++wrong_owner, first_bad = g;
    if (g < 1 || g > n) continue;
    const Rec want = expected_record(lat, g, position_at(lat, g, epoch), epoch);
    if (!same_body(record_of(s.bodies, b, rank), want)) ++wrong_record, first_bad = g;
  }
  INFO("rank " << rank << ", epoch " << epoch << ", owned " << s.bodies.n_owned << ", a bad gid "
               << first_bad);
  CHECK(wrong_owner == 0);
  CHECK(wrong_record == 0);
}

// The ghosts of this rank against brute force over all owned bodies (`all`, from allgather).
void check_ghosts(const core::State& s, const BlockPartition& partition, double reach,
                  const Lattice& lat, const std::vector<Rec>& all, int epoch) {
  const int rank = world_rank();
  const Gid n = lat.count();
  int duplicates = 0, out_of_range = 0;
  const std::vector<Rec> table = by_gid(all, n, &duplicates, &out_of_range);
  const core::BodyStore& bd = s.bodies;
  const std::vector<int> my_blocks = partition.blocks_of(rank);

  std::vector<char> is_ghost(n + 1, 0);
  int ghost_dup = 0, ghost_owned_here = 0, ghost_bad_gid = 0, ghost_bad_record = 0;
  Gid first_bad = 0;
  for (std::size_t i = bd.n_owned; i < bd.size(); ++i) {
    const Gid g = bd.gid[i];
    if (g < 1 || g > n || table[g].gid == 0) {
      ++ghost_bad_gid;
      continue;
    }
    if (is_ghost[g]) ++ghost_dup, first_bad = g;
    is_ghost[g] = 1;
    if (table[g].rank == rank) ++ghost_owned_here, first_bad = g;
    if (!same_body(record_of(bd, i, rank), table[g])) ++ghost_bad_record, first_bad = g;
  }
  // Brute force: bodies owned elsewhere within reach of a block of this rank (what the halo
  // promises), and within reach of a body owned here (what the pair list needs).
  int missing_block = 0, junk = 0, missing_needed = 0, needed_outside_blocks = 0;
  std::size_t near_blocks = 0, needed = 0;
  for (Gid g = 1; g <= n; ++g) {
    const Rec& r = table[g];
    if (r.gid == 0 || r.rank == rank) continue;
    const Vec3 x(r.x[0], r.x[1], r.x[2]);
    bool near_block = false;
    for (const int blk : my_blocks)
      if (distance_to_block(partition.grid(), blk, x) < reach) {
        near_block = true;
        break;
      }
    bool near_body = false;
    for (std::size_t b = 0; b < bd.n_owned && !near_body; ++b)
      near_body = (bd.x[b] - x).norm() < reach;
    near_blocks += near_block;
    needed += near_body;
    if (near_block && !is_ghost[g]) ++missing_block, first_bad = g;
    if (!near_block && is_ghost[g]) ++junk, first_bad = g;
    if (near_body && !is_ghost[g]) ++missing_needed, first_bad = g;
    if (near_body && !near_block) ++needed_outside_blocks;
  }
  INFO("rank " << rank << ", epoch " << epoch << ", owned " << bd.n_owned << ", ghosts "
               << bd.n_ghost() << ", near my blocks " << near_blocks << ", near my bodies "
               << needed << ", a bad gid " << first_bad);
  CHECK(ghost_bad_gid == 0);
  CHECK(ghost_dup == 0);
  CHECK(ghost_owned_here == 0);
  CHECK(ghost_bad_record == 0);
  CHECK(missing_needed == 0);         // (a) completeness: every body within reach of an owned body
  CHECK(junk == 0);                   // (b) every ghost within reach of a block of this rank
  CHECK(missing_block == 0);          //     and all of those are ghosts
  CHECK(needed_outside_blocks == 0);  // sanity of the oracle: owned bodies lie in own blocks
}

// After update_ghosts: every ghost equals its owner bit for bit (all from allgather).
void check_ghost_update(const core::State& s, const Lattice& lat, const std::vector<Rec>& all,
                        const std::vector<Gid>& ghosts_before, int epoch) {
  const int rank = world_rank();
  const Gid n = lat.count();
  int duplicates = 0, out_of_range = 0;
  const std::vector<Rec> table = by_gid(all, n, &duplicates, &out_of_range);
  const core::BodyStore& bd = s.bodies;
  CHECK(bd.n_ghost() == ghosts_before.size());
  int changed_gid = 0, stale = 0, unexpected = 0;
  Gid first_bad = 0;
  for (std::size_t i = bd.n_owned; i < bd.size(); ++i) {
    const Gid g = bd.gid[i];
    const std::size_t k = i - bd.n_owned;
    if (k >= ghosts_before.size() || ghosts_before[k] != g) ++changed_gid;
    if (g < 1 || g > n || table[g].gid == 0) continue;
    const Rec mine = record_of(bd, i, rank);
    if (!same_body(mine, table[g])) ++stale, first_bad = g;
    const Rec want = expected_record(lat, g, nudged_position(lat, g, epoch), epoch + 1);
    if (!same_motion(mine, want)) ++unexpected, first_bad = g;
  }
  INFO("rank " << rank << ", epoch " << epoch << ", ghosts " << bd.n_ghost() << ", a bad gid "
               << first_bad);
  CHECK(changed_gid == 0);
  CHECK(stale == 0);
  CHECK(unexpected == 0);
}

// Which histories rank `me` must hold after the migrate of `epoch` (every rank can compute every
// body's old and new owner from its gid; `old_partition` is the one before the migrate, which may
// have rebalanced): those it put in transit itself (a sender keeps its copy) and those of which a
// body leaves another rank for `me`. Returns how many of them come from other ranks.
std::int64_t expected_histories(const BlockPartition& old_partition,
                                const BlockPartition& partition, const Lattice& lat, int epoch,
                                int me, std::vector<KeyedHistory>* pairs,
                                std::vector<KeyedWallHistory>* walls) {
  const Gid n = lat.count();
  std::vector<int> before(n + 1), after(n + 1);
  for (Gid g = 1; g <= n; ++g) {
    before[g] = old_partition.rank_of(position_at(lat, g, epoch - 1));
    after[g] = partition.rank_of(position_at(lat, g, epoch));
  }
  // Body h leaves rank o for `me`.
  auto leaves_to_me = [&](Gid h, int o) { return o != me && before[h] == o && after[h] == me; };
  std::int64_t arrivals = 0;
  for (Gid g = 1; g <= n; ++g) {
    const int o = before[g];
    const std::size_t n_before = pairs->size() + walls->size();
    const Gid p = partner_of(g, n), p2 = partner2_of(g, n);
    if (o == me || leaves_to_me(g, o) || leaves_to_me(p, o))
      pairs->push_back(pair_entry(g, n, epoch, 1));
    if (o == me || leaves_to_me(g, o) || leaves_to_me(p2, o))
      pairs->push_back(pair_entry(g, n, epoch, 2));
    if (o == me || leaves_to_me(g, o)) walls->push_back(wall_entry(g, epoch));
    if (o != me) arrivals += static_cast<std::int64_t>(pairs->size() + walls->size() - n_before);
  }
  std::sort(pairs->begin(), pairs->end(), key_less);
  std::sort(walls->begin(), walls->end(),
            [](const auto& a, const auto& b) { return a.pebble_key < b.pebble_key; });
  return arrivals;
}

void check_histories(core::State& s, const BlockPartition& old_partition,
                     const BlockPartition& partition, const Lattice& lat, int epoch) {
  const int rank = world_rank();
  std::vector<KeyedHistory> want_pairs, got_pairs = s.carried_histories;
  std::vector<KeyedWallHistory> want_walls, got_walls = s.carried_wall_histories;
  const std::int64_t arrived =
      expected_histories(old_partition, partition, lat, epoch, rank, &want_pairs, &want_walls);
  std::sort(got_pairs.begin(), got_pairs.end(), key_less);
  std::sort(got_walls.begin(), got_walls.end(),
            [](const auto& a, const auto& b) { return a.pebble_key < b.pebble_key; });
  INFO("rank " << rank << ", epoch " << epoch);
  CHECK(got_pairs.size() == want_pairs.size());
  CHECK(got_walls.size() == want_walls.size());
  int bad_pairs = 0, bad_walls = 0;
  for (std::size_t k = 0; k < std::min(got_pairs.size(), want_pairs.size()); ++k)
    bad_pairs += got_pairs[k].key1 != want_pairs[k].key1 ||
                 got_pairs[k].key2 != want_pairs[k].key2 ||
                 !same_history(got_pairs[k].h, want_pairs[k].h);
  for (std::size_t k = 0; k < std::min(got_walls.size(), want_walls.size()); ++k)
    bad_walls += !same_wall_history(got_walls[k], want_walls[k]);
  CHECK(bad_pairs == 0);
  CHECK(bad_walls == 0);
  // On more than one rank some histories must actually have travelled.
  std::int64_t total = 0;
  MPI_Allreduce(&arrived, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  if (world_size() > 1) CHECK(total > 0);
}

// slab_axis 0..2: slabs; -1: METIS; 3: a brick grid.
par::InitialSplit split_of(int slab_axis) {
  if (slab_axis < 0) return par::InitialSplit::metis();
  return slab_axis < 3 ? par::InitialSplit::slabs(slab_axis) : par::InitialSplit::bricks();
}

std::string split_name(int slab_axis) {
  if (slab_axis < 0) return "METIS";
  return slab_axis < 3 ? "slabs along " + std::to_string(slab_axis) : std::string("bricks");
}

// The migration, ghost and update scenario on one partition (every check collective).
// rebalance: the halo's threshold (0: never; the corner epoch is far above any threshold).
void run_migration_scenario(int slab_axis, double rebalance) {
  const Lattice& lat = kGas;
  const Gid n = lat.count();
  core::State s = make_gas(lat, false, true);
  par::MpiCollectives col(MPI_COMM_WORLD);
  const double reach = par::interaction_reach(s, col);
  double r_max = 0.0;
  for (Gid g = 1; g <= n; ++g) r_max = std::max(r_max, radius_of(g));
  CHECK(reach == 2.0 * r_max + kSkin);
  par::MpiHalo halo(MPI_COMM_WORLD, par::initial_partition(MPI_COMM_WORLD, s, reach, split_of(slab_axis)),
                    reach, par::RebalancePolicy{rebalance});
  int owners_seen = 0;  // over all epochs: how often a rank owned nothing
  for (int epoch = 0; epoch < kEpochs; ++epoch) {
    INFO("epoch " << epoch);
    const BlockPartition old_partition = halo.partition();
    if (epoch > 0) {
      // Move the owned bodies; put the histories of their contacts in transit.
      s.carried_histories.clear();
      s.carried_wall_histories.clear();
      for (std::size_t b = 0; b < s.bodies.n_owned; ++b) {
        const Gid g = s.bodies.gid[b];
        s.bodies.x[b] = position_at(lat, g, epoch);
        s.carried_histories.push_back(pair_entry(g, n, epoch, 1));
        s.carried_histories.push_back(pair_entry(g, n, epoch, 2));
        s.carried_wall_histories.push_back(wall_entry(g, epoch));
      }
    }
    halo.migrate(s);
    const BlockPartition& partition = halo.partition();
    CHECK(same_on_every_rank(partition.owner()));
    const std::vector<Rec> owned = allgather_owned(s);
    check_ownership(s, partition, lat, epoch, owned);
    if (epoch > 0) check_histories(s, old_partition, partition, lat, epoch);
    owners_seen += s.bodies.n_owned == 0;

    halo.exchange_ghosts(s);
    check_ghosts(s, partition, reach, lat, owned, epoch);

    // The owners move a little (less than skin/2) and change velocity, spin and orientation.
    std::vector<Gid> ghosts_before(s.bodies.gid.begin() + s.bodies.n_owned, s.bodies.gid.end());
    for (std::size_t b = 0; b < s.bodies.n_owned; ++b) {
      const Gid g = s.bodies.gid[b];
      const Motion m = motion_of(g, epoch + 1);
      s.bodies.x[b] = nudged_position(lat, g, epoch);
      s.bodies.v[b] = m.v;
      s.bodies.w[b] = m.w;
      s.bodies.q[b] = m.q;
    }
    halo.update_ghosts(s);
    check_ghost_update(s, lat, allgather_owned(s), ghosts_before, epoch);
  }
  // Epoch 4 crowds every body into one corner: on more than one rank some rank owned nothing.
  int empty_total = 0;
  MPI_Allreduce(&owners_seen, &empty_total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  const core::HaloStats stats = halo.stats();
  INFO("bytes sent " << stats.bytes_sent << ", messages " << stats.messages_sent << ", rebalances "
                     << stats.rebalances << " (last " << stats.last_imbalance_before << " -> "
                     << stats.last_imbalance_after << ")");
  if (world_size() > 1) {
    CHECK(stats.messages_sent > 0);
    if (rebalance == 0.0) CHECK(empty_total > 0);
    if (rebalance == 0.0) CHECK(stats.rebalances == 0);
    if (rebalance > 1.0) CHECK(stats.rebalances > 0);
  }
}

// ---------------------------------------------------------------------------------------------
// Dynamics: the state hash at checkpoints against the same gas on one process.

constexpr int kCheckpoints[] = {1, 10, 100, 500, 1000, 1500, 2000};

struct RunResult {
  std::vector<std::string> hashes;  // at each checkpoint <= steps
  std::int64_t contacts = 0, wall_contacts = 0, rebuilds = 0;
  double kinetic_energy = 0.0, dt_critical = 0.0;
};

// The state has had its first rebuild.
RunResult run_dynamics(core::State& s, core::Halo& halo, core::Collectives& col, int steps) {
  RunResult out;
  core::StageTimers timers;
  out.dt_critical = s.dt_critical;
  for (int step = 1; step <= steps; ++step) {
    core::advance(s, halo, col, timers);
    if (std::find(std::begin(kCheckpoints), std::end(kCheckpoints), step) !=
            std::end(kCheckpoints) ||
        step == steps)
      out.hashes.push_back(core::state_hash(s, col));
  }
  const core::Measures m = core::measure(s, col);
  out.contacts = m.contacts;
  out.wall_contacts = m.wall_contacts;
  out.kinetic_energy = m.kinetic_energy;
  out.rebuilds = s.rebuilds;
  return out;
}

// The one-process reference (rank 0, MPI_COMM_SELF, SingleRankHalo), broadcast to every rank and
// kept for later test cases. Collective.
const RunResult& reference(const Lattice& lat, int steps) {
  static std::map<std::string, RunResult> cache;
  const std::string key = std::string(lat.name) + "/" + std::to_string(steps);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  RunResult r;
  std::vector<char> text;
  if (world_rank() == 0) {
    core::State s = make_gas(lat, true, false);
    par::MpiCollectives self(MPI_COMM_SELF);
    par::SingleRankHalo halo;
    core::rebuild(s, halo, self);
    r = run_dynamics(s, halo, self, steps);
    for (const std::string& h : r.hashes)
      text.insert(text.end(), h.begin(), h.end()), text.push_back('\n');
  }
  int len = static_cast<int>(text.size());
  MPI_Bcast(&len, 1, MPI_INT, 0, MPI_COMM_WORLD);
  text.resize(len);
  MPI_Bcast(text.data(), len, MPI_CHAR, 0, MPI_COMM_WORLD);
  std::int64_t ints[3] = {r.contacts, r.wall_contacts, r.rebuilds};
  double reals[2] = {r.kinetic_energy, r.dt_critical};
  MPI_Bcast(ints, 3, MPI_INT64_T, 0, MPI_COMM_WORLD);
  MPI_Bcast(reals, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  r.hashes.clear();
  std::string line;
  for (const char c : text) {
    if (c == '\n')
      r.hashes.push_back(line), line.clear();
    else
      line.push_back(c);
  }
  r.contacts = ints[0], r.wall_contacts = ints[1], r.rebuilds = ints[2];
  r.kinetic_energy = reals[0], r.dt_critical = reals[1];
  return cache.emplace(key, r).first->second;
}

// Owner of every gid (collective).
std::vector<int> owners(const core::State& s, Gid n) {
  std::vector<int> owner(n + 1, -1);
  for (const Rec& r : allgather_owned(s))
    if (r.gid >= 1 && r.gid <= n) owner[r.gid] = r.rank;
  return owner;
}

void check_same_run(const RunResult& got, const RunResult& want) {
  CHECK(got.hashes.size() == want.hashes.size());
  std::size_t first_diff = want.hashes.size();
  for (std::size_t k = 0; k < std::min(got.hashes.size(), want.hashes.size()); ++k)
    if (got.hashes[k] != want.hashes[k]) {
      first_diff = k;
      break;
    }
  INFO("first differing checkpoint: " << (first_diff < std::size(kCheckpoints)
                                              ? "step " + std::to_string(kCheckpoints[first_diff])
                                              : std::string("none")));
  CHECK(got.hashes == want.hashes);
  CHECK(got.contacts == want.contacts);
  CHECK(got.wall_contacts == want.wall_contacts);
  CHECK(std::bit_cast<std::uint64_t>(got.kinetic_energy) ==
        std::bit_cast<std::uint64_t>(want.kinetic_energy));
  CHECK(got.rebuilds == want.rebuilds);
  CHECK(std::bit_cast<std::uint64_t>(got.dt_critical) ==
        std::bit_cast<std::uint64_t>(want.dt_critical));
}

}  // namespace

TEST_CASE(
    "migration keeps every gid once, at rank_of(x), with its record and histories; ghosts "
    "equal the brute-force set and follow their owners",
    "[mpi][halo]") {
  struct Variant {
    int slab_axis;
    double rebalance;
  };
  for (const Variant v : {Variant{-1, 0.0}, Variant{0, 0.0}, Variant{2, 0.0}, Variant{3, 0.0},
                          Variant{-1, 1.2}}) {
    DYNAMIC_SECTION("on " << world_size() << " ranks, " << split_name(v.slab_axis)
                          << (v.rebalance > 0.0 ? ", rebalancing" : "")) {
      run_migration_scenario(v.slab_axis, v.rebalance);
    }
  }
}

TEST_CASE(
    "2000 steps of a gas in a box give the one-process state hash on METIS and slab "
    "partitions",
    "[mpi][halo][dynamics]") {
  constexpr int kSteps = 2000;
  const Gid n = kGas.count();
  const RunResult& want = reference(kGas, kSteps);
  INFO("reference: " << want.rebuilds << " rebuilds, " << want.contacts << " contacts, "
                     << want.wall_contacts << " wall contacts, dt_critical " << want.dt_critical);
  CHECK(want.hashes.size() == std::size(kCheckpoints));
  CHECK(want.dt_critical > 2.0 * kDt);
  CHECK(want.rebuilds > 20);  // bodies move: many rebuilds, hence migrations
  CHECK(want.contacts > 0);
  // The gas settles to the bottom: z slabs and the initial METIS parts become unbalanced, so the
  // rebalancing variants re-partition during the run. The last variant re-partitions on measured
  // time at nearly every rebuild (a threshold of 1.0001 over windows of 0.1 ms: timing noise
  // fires it), with shares that change each time, and must still give the one-process bits.
  struct Variant {
    int slab_axis;
    double rebalance;
    double time_threshold = 0.0;
  };
  for (const Variant v :
       {Variant{-1, 0.0}, Variant{0, 0.0}, Variant{1, 0.0}, Variant{3, 0.0}, Variant{-1, 1.1},
        Variant{2, 1.1}, Variant{-1, 0.0, 1.0001}}) {
    DYNAMIC_SECTION("on " << world_size() << " ranks, " << split_name(v.slab_axis)
                          << (v.rebalance > 0.0 ? ", rebalancing" : "")
                          << (v.time_threshold > 0.0 ? ", rebalancing on time noise" : "")) {
      core::State s = make_gas(kGas, true, false);
      par::MpiCollectives col(MPI_COMM_WORLD);
      const double reach = par::interaction_reach(s, col);
      par::MpiHalo halo(MPI_COMM_WORLD,
                        par::initial_partition(MPI_COMM_WORLD, s, reach, split_of(v.slab_axis)), reach,
                        par::RebalancePolicy{v.rebalance, v.time_threshold, 1e-4});
      core::rebuild(s, halo, col);
      const std::vector<int> owner_start = owners(s, n);
      const RunResult got = run_dynamics(s, halo, col, kSteps);
      const std::vector<int> owner_end = owners(s, n);
      int moved = 0, lost = 0;
      for (Gid g = 1; g <= n; ++g)
        moved += owner_start[g] != owner_end[g], lost += owner_end[g] < 0;
      const std::int64_t owned = col.sum(static_cast<std::int64_t>(s.bodies.n_owned));
      const core::HaloStats stats = halo.stats();
      INFO("bodies that changed rank "
           << moved << ", halo bytes " << stats.bytes_sent << ", messages " << stats.messages_sent
           << ", rebalances " << stats.rebalances << " (last " << stats.last_imbalance_before
           << " -> " << stats.last_imbalance_after << ")");
      CHECK(owned == n);
      CHECK(lost == 0);
      if (world_size() > 1) CHECK(moved > 0);
      // The z slabs surely go out of balance as the gas settles (METIS parts may not: on 2 ranks
      // they split across z).
      if (world_size() > 1 && v.rebalance > 0.0 && v.slab_axis == 2) CHECK(stats.rebalances > 0);
      if (v.rebalance == 0.0 && v.time_threshold == 0.0) CHECK(stats.rebalances == 0);
      if (world_size() > 1 && v.time_threshold > 0.0) CHECK(stats.time_rebalances > 2);
      if (world_size() == 1 || v.time_threshold == 0.0) CHECK(stats.time_rebalances == 0);
      check_same_run(got, want);
    }
  }
}

TEST_CASE(
    "a rebalance on measured time moves each rank's share of the pebbles half-way toward its "
    "speed, and only once a window of work has been measured",
    "[mpi][halo]") {
  const int rank = world_rank(), size = world_size();
  core::State s = make_gas(kGas, true, false);
  par::MpiCollectives col(MPI_COMM_WORLD);
  const double reach = par::interaction_reach(s, col);
  par::MpiHalo halo(MPI_COMM_WORLD, par::initial_partition(MPI_COMM_WORLD, s, reach), reach,
                    par::RebalancePolicy{0.0, 1.1, 0.5, par::WorkModel::pebbles_only()});
  core::rebuild(s, halo, col);
  const double total = double(col.sum(static_cast<std::int64_t>(s.bodies.n_owned)));
  DYNAMIC_SECTION("on " << size << " ranks") {
    // Half a window, rank 0 seemingly three times slower: no decision yet.
    s.work_seconds = rank == 0 ? 0.3 : 0.1;
    core::rebuild(s, halo, col);
    CHECK(halo.stats().rebalances == 0);
    // A full window (mean 0.6 s on 2 ranks): rank 0 took 3 s for what the others did in 1 s.
    s.work_seconds = rank == 0 ? 3.0 : 1.0;
    const std::vector<double> owned_before =
        col.gather_all(std::vector<double>{double(s.bodies.n_owned)});
    core::rebuild(s, halo, col);
    const core::HaloStats stats = halo.stats();
    if (size == 1) {
      CHECK(stats.rebalances == 0);
      CHECK(stats.share == 1.0);
    } else {
      CHECK(stats.rebalances == 1);
      CHECK(stats.time_rebalances == 1);
      CHECK_THAT(stats.last_work_imbalance,
                 Catch::Matchers::WithinRel(3.0 / ((3.0 + size - 1) / size), 1e-12));
      // Speed = owned pebbles / work seconds; the shares go half-way (geometric mean) from the
      // equal ones to those in proportion to the speeds.
      std::vector<double> speed(size), want(size);
      double sum = 0.0, norm = 0.0;
      for (int r = 0; r < size; ++r) sum += speed[r] = owned_before[r] / (r == 0 ? 3.0 : 1.0);
      for (int r = 0; r < size; ++r) norm += want[r] = std::sqrt(speed[r] / sum / size);
      const std::vector<double>& shares = halo.partition().shares();
      REQUIRE(shares.size() == std::size_t(size));
      for (int r = 0; r < size; ++r)
        CHECK_THAT(shares[r], Catch::Matchers::WithinRel(want[r] / norm, 1e-12));
      CHECK(shares[0] < 0.8 / size);  // the slow rank gets clearly less than an equal share
      // METIS meets the shares within its 5 % tolerance (plus a block's worth).
      const double mine = double(s.bodies.n_owned) / total;
      INFO("rank " << rank << " owns " << mine << " of the bodies, its share " << shares[rank]);
      CHECK(mine <= 1.1 * shares[rank]);
      CHECK(mine >= 0.8 * shares[rank]);
      CHECK(double(col.sum(static_cast<std::int64_t>(s.bodies.n_owned))) == total);
      // The next window has just begun: another rebuild does not re-partition, even though the
      // pebbles are now far from equal (the pebble trigger is off; it would measure them against
      // the shares).
      core::rebuild(s, halo, col);
      CHECK(halo.stats().rebalances == 1);
    }
  }
}

TEST_CASE(
    "a slab partition where a rank owns nothing (and on 2 ranks holds only ghosts) runs "
    "without hanging and gives the one-process hash",
    "[mpi][halo][dynamics]") {
  constexpr int kSteps = 500;
  const int rank = world_rank(), size = world_size();
  const Gid n = kCornerGas.count();
  const RunResult& want = reference(kCornerGas, kSteps);
  DYNAMIC_SECTION("on " << size << " ranks") {
    core::State s = make_gas(kCornerGas, true, false);
    par::MpiCollectives col(MPI_COMM_WORLD);
    const double reach = par::interaction_reach(s, col);
    // The gas fills [0, 18 mm]^3 (walls at -0.5 and 18.5 mm); 4 mm blocks from -2 mm, 10 along x:
    // 2 ranks split at x = 18 mm (rank 1 owns nothing, gets ghosts), 3 ranks at 14 and 26 mm
    // (rank 2 owns nothing and is out of reach).
    BlockGrid grid;
    grid.lo = Vec3::Constant(-2e-3);
    grid.block_size = Vec3::Constant(4e-3);
    grid.dims = {10, 6, 6};
    CHECK(grid.block_size.minCoeff() >= reach);
    par::MpiHalo halo(MPI_COMM_WORLD, BlockPartition::slabs(size, grid, 0), reach);
    core::rebuild(s, halo, col);
    const std::size_t owned_start = s.bodies.n_owned, ghosts_start = s.bodies.n_ghost();
    const RunResult got = run_dynamics(s, halo, col, kSteps);
    const std::int64_t owned = col.sum(static_cast<std::int64_t>(s.bodies.n_owned));
    INFO("rank " << rank << ": owned " << owned_start << " -> " << s.bodies.n_owned << ", ghosts "
                 << ghosts_start << " -> " << s.bodies.n_ghost());
    CHECK(owned == n);
    if (size > 1 && rank == size - 1) {
      CHECK(owned_start == 0);
      CHECK(s.bodies.n_owned == 0);
      if (size == 2) CHECK(ghosts_start > 0);
      if (size == 3) CHECK(ghosts_start == 0);
    }
    if (size == 3 && rank == 1) CHECK(owned_start > 0);
    check_same_run(got, want);
  }
}

TEST_CASE(
    "broken bonds between bodies beyond the ghost reach travel with them, are held once by the "
    "first pebble's owner and leave the one-process run unchanged",
    "[mpi][halo][dynamics][bonds]") {
  const RunResult& want = reference(kGas, 500);  // the same gas, without bonds
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    const Gid n = kGas.count();
    core::State s = make_gas(kGas, true, false);
    s.bond_models.push_back(core::BondModel{});  // never evaluated: every bond is broken
    std::int64_t added = 0;
    for (Gid g = 1; 2 * g < n; g += 7, ++added) {  // partners mirrored through the box centre
      core::Bond b = core::make_bond(key_of(g, 0), key_of(n + 1 - g, 0), 0);
      b.state = core::BondState::kBrokenTension;
      s.bonds.bonds.push_back(b);
    }
    par::MpiCollectives col(MPI_COMM_WORLD);
    const double reach = par::interaction_reach(s, col);
    par::MpiHalo halo(MPI_COMM_WORLD, par::initial_partition(MPI_COMM_WORLD, s, reach, split_of(-1)),
                      reach, par::RebalancePolicy{1.1});
    core::rebuild(s, halo, col);
    check_same_run(run_dynamics(s, halo, col, 500), want);
    std::int64_t held = 0, far = 0;
    const core::BondList& bl = s.bonds;
    for (std::size_t k = 0; k < bl.size(); ++k) {
      const int i = bl.pebble1[k], j = bl.pebble2[k];
      held += i >= 0 && static_cast<std::size_t>(s.pebbles.body[i]) < s.bodies.n_owned;
      far += i < 0 || j < 0;
    }
    CHECK(col.sum(held) == added);                       // each bond counted by one rank
    if (world_size() > 1) CHECK(col.sum(far) > 0);       // the case is exercised: pebbles off-rank
  }
}
