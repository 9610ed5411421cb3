// Halo for a communicator of one rank: every body is owned, there are no ghosts, nothing moves
// between ranks. The MPI decomposition (METIS blocks, ghosts, migration) replaces it on more
// ranks.
#pragma once
#include "core/interfaces.hpp"
#include "core/state.hpp"

namespace dem::par {

class SingleRankHalo final : public core::Halo {
 public:
  void migrate(core::State& state) override { state.bodies.n_owned = state.bodies.size(); }
  void exchange_ghosts(core::State&) override {}
  void update_ghosts(core::State&) override {}
};

}  // namespace dem::par
