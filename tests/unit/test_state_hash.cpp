#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "core/counter_rng.hpp"
#include "core/state_hash.hpp"

using namespace dem::core;

namespace {

struct Record {
  Gid gid;
  std::vector<double> values;
};

std::vector<Record> random_records(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<Record> records;
  for (int i = 0; i < n; ++i)
    records.push_back({3 * i + 1, {normal(rng), normal(rng), normal(rng)}});
  return records;
}

StateHash hash_of(const std::vector<Record>& records) {
  StateHash hash;
  for (const Record& r : records) hash.add_record(r.gid, r.values);
  return hash;
}

double flip_bit(double x, int bit) {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) ^ (std::uint64_t{1} << bit));
}

}  // namespace

TEST_CASE("state hash does not depend on record order or split", "[unit][hash]") {
  std::vector<Record> records = random_records(1000, 1);
  const StateHash reference = hash_of(records);
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(records.begin(), records.end(), rng);
    CHECK(hash_of(records).value() == reference.value());
    // Two "ranks" reduced through sum() and count(), as an MPI reduction would.
    const std::vector<Record> first(records.begin(), records.begin() + 200 * trial);
    const std::vector<Record> second(records.begin() + 200 * trial, records.end());
    const StateHash a = hash_of(first);
    const StateHash b = hash_of(second);
    CHECK(StateHash(a.sum() + b.sum(), a.count() + b.count()).value() == reference.value());
    StateHash merged = a;
    merged += b;
    CHECK(merged.value() == reference.value());
  }
  CHECK(reference.count() == 1000);
}

TEST_CASE("state hash changes when any bit of any field changes", "[unit][hash]") {
  std::vector<Record> records = random_records(100, 3);
  const std::uint64_t reference = hash_of(records).value();
  std::set<std::uint64_t> seen{reference};
  for (int bit = 0; bit < 64; ++bit) {
    std::vector<Record> changed = records;
    changed[17].values[1] = flip_bit(changed[17].values[1], bit);
    seen.insert(hash_of(changed).value());
    changed = records;
    changed[42].gid ^= Gid{1} << bit;
    seen.insert(hash_of(changed).value());
  }
  CHECK(seen.size() == 1 + 2 * 64);  // every one-bit change gives its own hash
}

TEST_CASE("state hash tells apart signed zeros, NaN payloads, duplicates and lengths",
          "[unit][hash]") {
  const auto one = [](Gid gid, std::vector<double> values) {
    StateHash hash;
    hash.add_record(gid, values);
    return hash.value();
  };
  CHECK(one(5, {0.0}) != one(5, {-0.0}));
  const double nan_a = std::numeric_limits<double>::quiet_NaN();
  const double nan_b = flip_bit(nan_a, 3);
  REQUIRE(std::isnan(nan_b));
  CHECK(one(5, {nan_a}) != one(5, {nan_b}));
  CHECK(one(5, {1.0, 0.0}) != one(5, {1.0}));
  CHECK(one(5, {1.0, 2.0}) != one(5, {2.0, 1.0}));
  CHECK(one(5, {1.0}) != one(6, {1.0}));

  StateHash once;
  once.add_record(5, std::vector<double>{1.0});
  StateHash twice = once;
  twice += once;
  CHECK(twice.value() != once.value());
  CHECK(twice.value() != StateHash().value());  // duplicates do not cancel as with XOR
  CHECK(StateHash(once.sum(), 1).value() != StateHash(once.sum(), 2).value());  // count mixed in
}

TEST_CASE("state hash hex is the value in 16 hex digits", "[unit][hash]") {
  const StateHash hash = hash_of(random_records(10, 4));
  const std::string text = hash.hex();
  REQUIRE(text.size() == 16);
  CHECK(std::stoull(text, nullptr, 16) == hash.value());
  CHECK(StateHash(0, 0).hex().size() == 16);
}

TEST_CASE("hash_words has a strong avalanche", "[unit][hash]") {
  std::mt19937_64 rng(5);
  double flipped = 0;
  int trials = 0;
  for (int t = 0; t < 200; ++t) {
    std::uint64_t words[4] = {rng(), rng(), rng(), rng()};
    const std::uint64_t base = hash_words(words, 4);
    for (int w = 0; w < 4; ++w) {
      for (int bit = 0; bit < 64; bit += 7) {
        words[w] ^= std::uint64_t{1} << bit;
        flipped += std::popcount(base ^ hash_words(words, 4));
        words[w] ^= std::uint64_t{1} << bit;
        ++trials;
      }
    }
  }
  CHECK(flipped / trials == Approx(32.0).margin(0.5));
  CHECK(hash_words(nullptr, 0) != hash_words(std::vector<std::uint64_t>{0}.data(), 1));
}

TEST_CASE("counter rng is a pure function of its key", "[unit][rng]") {
  CHECK(counter_bits(7, kPurposeVelocity, 12, 3) == counter_bits(7, kPurposeVelocity, 12, 3));
  CHECK(counter_uniform(7, kPurposePacking, 12, 3) == counter_uniform(7, kPurposePacking, 12, 3));
  CHECK(counter_normal(7, kPurposeJitter, 12, 3) == counter_normal(7, kPurposeJitter, 12, 3));
  const std::uint64_t base = counter_bits(7, kPurposeVelocity, 12, 3);
  CHECK(counter_bits(8, kPurposeVelocity, 12, 3) != base);
  CHECK(counter_bits(7, kPurposeOrientation, 12, 3) != base);
  CHECK(counter_bits(7, kPurposeVelocity, 13, 3) != base);
  CHECK(counter_bits(7, kPurposeVelocity, 12, 4) != base);
  CHECK(counter_bits(0, 0, 0, 0) != 0);
  // Swapping words of the key must not give the same stream.
  CHECK(counter_bits(1, 2, 3, 4) != counter_bits(2, 1, 3, 4));
  CHECK(counter_bits(1, 2, 3, 4) != counter_bits(1, 2, 4, 3));

  std::set<std::uint64_t> by_id;
  for (std::uint64_t id = 0; id < 10000; ++id)
    by_id.insert(counter_bits(7, kPurposePacking, id, 0));
  CHECK(by_id.size() == 10000);
}

TEST_CASE("counter uniform lies in the half-open unit interval with the right mean and variance", "[unit][rng]") {
  constexpr int kDraws = 100000;
  double sum = 0;
  double sum_sq = 0;
  int out_of_range = 0;
  int bit_counts[64] = {};
  for (int i = 0; i < kDraws; ++i) {
    const double u = counter_uniform(2024, kPurposePacking, i / 10, i % 10);
    if (!(u >= 0.0 && u < 1.0)) ++out_of_range;
    sum += u;
    sum_sq += u * u;
    const std::uint64_t bits = counter_bits(2024, kPurposeJitter, i, 0);
    for (int b = 0; b < 64; ++b) bit_counts[b] += (bits >> b) & 1;
  }
  CHECK(out_of_range == 0);
  const double mean = sum / kDraws;
  const double variance = sum_sq / kDraws - mean * mean;
  CHECK(mean == Approx(0.5).margin(0.005));              // about 5 standard errors
  CHECK(variance == Approx(1.0 / 12.0).margin(0.0015));  // about 6 standard errors
  for (int b = 0; b < 64; ++b) CHECK(bit_counts[b] == Approx(kDraws / 2).margin(1500));
  // The largest possible draw is below 1.
  CHECK((static_cast<double>(~std::uint64_t{0} >> 11) * 0x1.0p-53) < 1.0);
}

TEST_CASE("counter normal has zero mean and unit variance", "[unit][rng]") {
  constexpr int kDraws = 100000;
  double sum = 0;
  double sum_sq = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double z = counter_normal(99, kPurposeVelocity, i, 0);
    REQUIRE(std::isfinite(z));
    sum += z;
    sum_sq += z * z;
  }
  const double mean = sum / kDraws;
  CHECK(mean == Approx(0.0).margin(0.02));
  CHECK(sum_sq / kDraws - mean * mean == Approx(1.0).margin(0.03));
}
