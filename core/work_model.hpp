// What a step costs, item by item, for balancing ranks (parallel/block_work.hpp). The cost of a
// step is not uniform per pebble: a clump body pays for Euler's equations, a pebble in a dense
// packing for its many candidate pairs, a geogrid node for its parallel bonds.
// WorkModel: the cost of each item in integer units (about ns per step on the reference machine).
// WorkItems: the items a rank held, summed over its steps, so that a run's stage timers divided
// by them measure the costs (bench/balance/calibrate.sh). A measurement, not state: neither
// hashed nor checkpointed.
#pragma once
#include <cstdint>

namespace dem::core {

struct WorkModel {
  std::int64_t body = 1, pebble = 0, pair = 0, bond = 0;  // >= 0, not all 0
  static WorkModel pebbles_only() { return {0, 1, 0, 0}; }
  // Measured on the reference machine (2-core Debian 12 CI machine) with
  // bench/balance/calibrate.sh: bench/RESULTS.md "Work weights".
  static WorkModel measured() { return {42, 7, 17, 71}; }
};

struct WorkItems {
  std::int64_t body_steps = 0;    // owned bodies, summed over steps
  std::int64_t pebble_steps = 0;  // their pebbles
  std::int64_t pair_steps = 0;    // candidate pairs held (rows of the pair list)
  std::int64_t bond_steps = 0;    // bonds held, intact or broken
};

}  // namespace dem::core
