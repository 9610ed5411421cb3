// A body as plain data (POD), as it travels between ranks (migration) and into checkpoints.
#pragma once
#include <cstdint>
#include <type_traits>

#include "core/body_store.hpp"

namespace dem::par {

// Everything a body carries from rank to rank (POD, sent as bytes).
struct BodyRecord {
  core::Gid gid;
  double x[3], q[4], v[3], w[3], angmom[3], inertia[3], f_applied[3], t_applied[3];
  double mass, scale;
  std::int32_t tmpl, material;
  std::uint8_t dof;
};
static_assert(std::is_trivially_copyable_v<BodyRecord>);

BodyRecord pack_body(const core::BodyStore& bodies, std::size_t i);
// Writes the record into index i (resized before); force and torque are zeroed.
void unpack_body(core::BodyStore& bodies, std::size_t i, const BodyRecord& record);

}  // namespace dem::par
