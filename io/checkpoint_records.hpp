// The per-record state a checkpoint holds, as plain data (routed between ranks as bytes, then
// written column by column), and the conversions from and to the core types.
#pragma once
#include <cstdint>
#include <type_traits>

#include "core/bond_list.hpp"
#include "core/pair_list.hpp"
#include "core/wall_contact_list.hpp"

namespace dem::io {

struct PebbleReferenceRecord {
  std::int64_t key;
  double x[3];
};

struct ContactRecord {
  std::int64_t key1, key2;
  double fs[3];
  double fn;
  std::uint8_t flags;
};

struct WallContactRecord {
  std::int64_t pebble_key;
  std::int32_t wall;
  std::uint8_t n_touch;
  double fs[core::kMaxWallTouches][3];
  double fn[core::kMaxWallTouches];
  double normal[core::kMaxWallTouches][3];
  std::uint8_t flags[core::kMaxWallTouches];
};

struct BondRecord {
  std::int64_t key1, key2;
  std::int32_t model;
  std::uint8_t state;
  double fs[3], mb[3], normal[3];
  double fn, mt;
};

struct BondBreakRecord {
  double time;
  std::int64_t key1, key2;
  std::uint8_t mode;
  double sigma, tau, point[3];
};

static_assert(std::is_trivially_copyable_v<ContactRecord> &&
              std::is_trivially_copyable_v<WallContactRecord> &&
              std::is_trivially_copyable_v<BondRecord> &&
              std::is_trivially_copyable_v<BondBreakRecord>);

inline void put(double* out, const core::Vec3& v) {
  for (int c = 0; c < 3; ++c) out[c] = v[c];
}
inline core::Vec3 vec(const double* in) { return core::Vec3(in[0], in[1], in[2]); }

inline ContactRecord to_record(const core::KeyedHistory& k) {
  ContactRecord r{k.key1, k.key2, {}, k.h.fn, k.h.flags};
  put(r.fs, k.h.fs);
  return r;
}
inline core::KeyedHistory from_record(const ContactRecord& r) {
  core::KeyedHistory k{r.key1, r.key2, {}};
  k.h.fs = vec(r.fs);
  k.h.fn = r.fn;
  k.h.flags = r.flags;
  return k;
}

inline WallContactRecord to_record(const core::KeyedWallHistory& k) {
  WallContactRecord r{};
  r.pebble_key = k.pebble_key;
  r.wall = k.wall;
  r.n_touch = k.n_touch;
  for (int t = 0; t < core::kMaxWallTouches; ++t) {
    put(r.fs[t], k.touch[t].h.fs);
    r.fn[t] = k.touch[t].h.fn;
    put(r.normal[t], k.touch[t].normal);
    r.flags[t] = k.touch[t].h.flags;
  }
  return r;
}
inline core::KeyedWallHistory from_record(const WallContactRecord& r) {
  core::KeyedWallHistory k{};
  k.pebble_key = r.pebble_key;
  k.wall = r.wall;
  k.n_touch = r.n_touch;
  for (int t = 0; t < core::kMaxWallTouches; ++t) {
    k.touch[t].h.fs = vec(r.fs[t]);
    k.touch[t].h.fn = r.fn[t];
    k.touch[t].h.flags = r.flags[t];
    k.touch[t].normal = vec(r.normal[t]);
  }
  return k;
}

inline BondRecord to_record(const core::Bond& b) {
  BondRecord r{b.key1, b.key2, b.model, static_cast<std::uint8_t>(b.state), {}, {}, {},
               b.h.fn, b.h.mt};
  put(r.fs, b.h.fs);
  put(r.mb, b.h.mb);
  put(r.normal, b.h.normal);
  return r;
}
inline core::Bond from_record(const BondRecord& r) {
  core::Bond b{r.key1, r.key2, r.model, static_cast<core::BondState>(r.state), {}};
  b.h.fs = vec(r.fs);
  b.h.mb = vec(r.mb);
  b.h.normal = vec(r.normal);
  b.h.fn = r.fn;
  b.h.mt = r.mt;
  return b;
}

inline BondBreakRecord to_record(const core::BondBreak& b) {
  BondBreakRecord r{b.time, b.key1, b.key2, static_cast<std::uint8_t>(b.mode), b.sigma, b.tau, {}};
  put(r.point, b.point);
  return r;
}
inline core::BondBreak from_record(const BondBreakRecord& r) {
  return {r.time, r.key1, r.key2, static_cast<core::BondState>(r.mode), r.sigma, r.tau,
          vec(r.point)};
}

}  // namespace dem::io
