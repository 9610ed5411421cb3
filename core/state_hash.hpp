// Order-independent hash of a set of body records, for checking that two runs (different rank
// counts, a restart, a migration) hold bit-identical state (DESIGN.md "Determinism").
//
// Each record (global id, then the exact bit patterns of its doubles: +0.0 and -0.0 differ, NaN
// payloads are kept) is hashed on its own with hash_words; the record hashes are combined by
// wrapping 64-bit addition, which is commutative and associative, so the result is the same for
// any order and any split over ranks, hence the same as hashing the records sorted by global id.
// Unlike XOR, a duplicated record does not cancel out. The record count is kept beside the sum
// and mixed into value(). MPI reduction (another module): sum() and count() are summed with
// wrapping uint64 addition (MPI_UINT64_T, MPI_SUM) and StateHash(sum, count) rebuilds the total.
// Not cryptographic: it detects accidental differences, not deliberate collisions.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "core/types.hpp"

namespace dem::core {

// Strong 64-bit hash of n words (length mixed in), chained through a bijective avalanche mix.
std::uint64_t hash_words(const std::uint64_t* words, std::size_t n);

class StateHash {
 public:
  StateHash() = default;
  StateHash(std::uint64_t sum, std::uint64_t count) : sum_(sum), count_(count) {}

  // Hash of (gid, bits of values[0], ..., bits of values[n-1]), i.e. hash_words on those words.
  void add_record(Gid gid, std::span<const double> values);

  StateHash& operator+=(const StateHash& other) {
    sum_ += other.sum_;
    count_ += other.count_;
    return *this;
  }

  std::uint64_t value() const;
  std::string hex() const;  // value() as 16 lower-case hex digits

  std::uint64_t sum() const { return sum_; }
  std::uint64_t count() const { return count_; }

 private:
  std::uint64_t sum_ = 0;
  std::uint64_t count_ = 0;
};

}  // namespace dem::core
