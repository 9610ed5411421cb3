// Contact fabric of a region at one moment (paper Fig 8, Table 1; MODELS.md f): the touching
// pebble contacts whose contact point lies in the region, gathered from every rank in the order
// of their pebble keys (so the result has the same bits on any rank count), analysed by
// core::fabric_2d (x-z projection, 10 degree bins, second-order Fourier coefficients) and
// core::fabric_3d (tensors). A collective.
#pragma once
#include <nlohmann/json.hpp>

#include "core/interfaces.hpp"
#include "core/packing.hpp"
#include "core/state.hpp"

namespace dem::cases {

// The record docs/tools/plot_fabric.py reads: label, counts, bins (bin_centres_rad, E, fn, ft),
// f0, a_c, theta_c, a_n, theta_n, a_t, theta_t (bin sums), lsq (least squares), the fabric-tensor
// a_c and theta_c, the largest normal force in the region, and the 3D invariants.
nlohmann::json measure_fabric(const core::State& state, const core::BoxRegion& region,
                              core::Collectives& collectives);

}  // namespace dem::cases
