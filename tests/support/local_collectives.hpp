// Collectives of a single process without MPI, for unit tests of core/ (the production code
// always runs through parallel/MpiCollectives, also on one rank).
#pragma once
#include "core/interfaces.hpp"

namespace dem::testing {

class LocalCollectives final : public core::Collectives {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  bool any(bool local) override { return local; }
  double max(double local) override { return local; }
  double min(double local) override { return local; }
  std::int64_t sum(std::int64_t local) override { return local; }
  std::uint64_t sum_wrapping(std::uint64_t local) override { return local; }
  void sum_exact(std::span<core::ExactSum>) override {}
  std::vector<double> gather_all(std::span<const double> local) override {
    return {local.begin(), local.end()};
  }
  void throw_if_any(const core::FaultFlags& faults) override {
    if (faults.raised()) throw core::RuntimeFault(faults.message());
  }
};

class LocalHalo final : public core::Halo {
 public:
  void migrate(core::State& state) override;
  void exchange_ghosts(core::State&) override {}
  void update_ghosts(core::State&) override {}
};

}  // namespace dem::testing
