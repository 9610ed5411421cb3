#include "support/local_collectives.hpp"

#include "core/state.hpp"

namespace dem::testing {

void LocalHalo::migrate(core::State& state) { state.bodies.n_owned = state.bodies.size(); }

}  // namespace dem::testing
