// Wall triangles for the snapshots (io/snapshot_frame.hpp WallSnapshot). Walls are replicated on
// every rank, so rank 0 alone writes them. A mesh wall gives its own triangles (world = mesh +
// origin). Infinite walls get a finite stand-in sized by the box around all pebbles (grown by the
// largest radius, so the drawn spheres fit): a plane becomes the rectangle in it that covers the
// box's shadow on it; a cylinder its side surface, 48 segments round, between its axial bounds,
// an unbounded end cut where the box's shadow on the axis ends. With no pebbles at all, planes
// and unbounded cylinders are left out. Display only: nothing here feeds the dynamics.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/interfaces.hpp"
#include "core/state.hpp"
#include "io/snapshot_frame.hpp"

namespace dem::cases {

struct Box {
  core::Vec3 lo, hi;
  bool empty() const { return !(lo.array() <= hi.array()).all(); }
};

// Collective: the box around every owned pebble sphere on every rank (exact: min and max).
Box pebble_box(const core::State& state, core::Collectives& collectives);

using Triangle = std::array<core::Vec3, 3>;
inline constexpr int kCylinderSegments = 48;
std::vector<Triangle> wall_triangles(const core::Wall& wall, const Box& pebbles);

struct WallRecords {
  std::vector<double> corners, force;
  std::vector<std::int32_t> wall;
  io::WallSnapshot view() const { return {corners, wall, force}; }
};

WallRecords wall_records(const std::vector<core::Wall>& walls, const Box& pebbles);

}  // namespace dem::cases
