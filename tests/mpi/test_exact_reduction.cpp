// MPI test of par::MpiCollectives on 1, 2 or 3 ranks (mpirun -np N). The exact sum of a fixed
// set of 10^5 doubles (magnitudes from 2^-1074 to DBL_MAX, both signs, large terms cancelling
// exactly) has the same bits however the values are split over the ranks and in whatever order
// each rank adds them, and equals both a single ExactSum over all values in one process and the
// closed form of the set. Also: max/min/sum/sum_wrapping/any, and throw_if_any making every rank
// throw the faulting rank's message. Failures are reduced over the ranks so every rank exits
// with the same code.
#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>

#include "mpi_test_main.hpp"
#include <cmath>
#include <limits>
#include <numeric>

#include "core/counter_rng.hpp"
#include "core/errors.hpp"
#include "core/exact_sum.hpp"
#include "parallel/mpi_collectives.hpp"

namespace {

using dem::testing::world_rank;
using dem::testing::world_size;

using dem::core::ExactSum;
using dem::core::str;
using dem::par::MpiCollectives;

constexpr std::uint64_t kSeed = 2718281828;
constexpr std::uint64_t kPurposeValue = 101, kPurposeShuffle = 102, kPurposeSplit = 103;
constexpr int kCancellingPairs = 40000;
constexpr int kSmallIntegers = 19000;  // multiples of 2^-30: their sum is the closed form
constexpr int kDenormals = 995;
constexpr int kValues = 2 * kCancellingPairs + kSmallIntegers + kDenormals + 5;
static_assert(kValues == 100000);

double uniform(std::uint64_t id, std::uint64_t counter) {
  return dem::core::counter_uniform(kSeed, kPurposeValue, id, counter);
}

// The global set, in a fixed shuffled order, with the exact sums of two of its parts.
struct ValueSet {
  std::vector<double> values;
  double total = 0.0;           // exact sum of all values
  double denormal_total = 0.0;  // exact sum of the values below 2^-1022 in magnitude
};

ValueSet make_values() {
  ValueSet set;
  std::vector<double>& v = set.values;
  for (int k = 0; k < kCancellingPairs; ++k) {  // +-m 2^e, e in [-1000, 1000], and its negation
    const double m = 1.0 + uniform(k, 0);
    const int e = static_cast<int>(uniform(k, 1) * 2001.0) - 1000;
    const double x = std::ldexp(uniform(k, 2) < 0.5 ? -m : m, e);
    v.push_back(x);
    v.push_back(-x);
  }
  std::int64_t integer_total = std::int64_t{3} << 28;  // in units of 2^-30: the 0.75 below
  for (int j = 0; j < kSmallIntegers; ++j) {
    const auto m = static_cast<std::int64_t>(uniform(100000 + j, 0) * 2097153.0) - 1048576;
    integer_total += m;
    v.push_back(std::ldexp(static_cast<double>(m), -30));
  }
  std::int64_t denormal_units = 0;  // in units of 2^-1074
  for (int j = 0; j < kDenormals; ++j) {
    const auto t = static_cast<std::int64_t>(uniform(200000 + j, 0) * 1048576.0) + 1;
    const std::int64_t signed_t = uniform(200000 + j, 1) < 0.5 ? -t : t;
    denormal_units += signed_t;
    v.push_back(std::ldexp(static_cast<double>(signed_t), -1074));
  }
  const double big = std::numeric_limits<double>::max();  // partial sums overflow a double
  for (const double x : {0.75, big, big, -big, -big}) v.push_back(x);

  // Shuffle by a counter-based key, so cancelling partners land far apart.
  std::vector<int> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  const auto key = [](int i) { return dem::core::counter_bits(kSeed, kPurposeShuffle, i, 0); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<double> shuffled(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) shuffled[i] = v[order[i]];
  v = std::move(shuffled);
  // |denormal_units| < 2^30 and |integer_total| < 2^36: both products are exact doubles, and
  // the denormals are far below half an ulp of the 2^-30 multiples, so they do not round it.
  set.total = std::ldexp(static_cast<double>(integer_total), -30);
  set.denormal_total = std::ldexp(static_cast<double>(denormal_units), -1074);
  return set;
}

enum class Split { round_robin, blocks, reversed_blocks, hashed, all_on_last };

const char* name_of(Split split) {
  switch (split) {
    case Split::round_robin:
      return "round robin";
    case Split::blocks:
      return "blocks";
    case Split::reversed_blocks:
      return "reversed blocks, added backwards";
    case Split::hashed:
      return "random by a counter-based hash";
    case Split::all_on_last:
      return "all on the last rank";
  }
  return "?";
}

// The indices of the values `rank` holds under `split`, in the order it adds them.
std::vector<int> indices_of(Split split, int rank, int size) {
  std::vector<int> mine;
  const auto block_of = [&](int r) {
    return std::pair{static_cast<int>(std::int64_t(kValues) * r / size),
                     static_cast<int>(std::int64_t(kValues) * (r + 1) / size)};
  };
  for (int i = 0; i < kValues; ++i) {
    bool take = false;
    if (split == Split::round_robin) take = i % size == rank;
    if (split == Split::blocks) take = i >= block_of(rank).first && i < block_of(rank).second;
    if (split == Split::reversed_blocks) {
      const auto [first, last] = block_of(size - 1 - rank);
      take = i >= first && i < last;
    }
    if (split == Split::hashed)
      take = dem::core::counter_bits(kSeed, kPurposeSplit, i, 0) % size == std::uint64_t(rank);
    if (split == Split::all_on_last) take = rank == size - 1;
    if (take) mine.push_back(i);
  }
  if (split == Split::reversed_blocks) std::reverse(mine.begin(), mine.end());
  return mine;
}

// Three accumulators: all values, the denormals only, and all values negated.
std::array<ExactSum, 3> accumulate(const ValueSet& set, const std::vector<int>& indices) {
  std::array<ExactSum, 3> sums;
  for (const int i : indices) {
    const double x = set.values[i];
    sums[0].add(x);
    if (std::abs(x) < std::numeric_limits<double>::min()) sums[1].add(x);
    sums[2].add(-x);
  }
  return sums;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Collective: whether every rank holds the same 64-bit word.
bool same_on_every_rank(std::uint64_t word, MPI_Comm comm) {
  std::uint64_t low = 0, high = 0;
  MPI_Allreduce(&word, &low, 1, MPI_UINT64_T, MPI_MIN, comm);
  MPI_Allreduce(&word, &high, 1, MPI_UINT64_T, MPI_MAX, comm);
  return low == word && high == word;
}

std::vector<std::int64_t> canonical_limbs(ExactSum sum) {
  sum.normalize();
  const std::int64_t* limbs = std::as_const(sum).limbs();
  return std::vector<std::int64_t>(limbs, limbs + ExactSum::kLimbs);
}

}  // namespace

TEST_CASE("exact sums have the same bits for any split of the values over the ranks",
          "[mpi][collectives][exact]") {
  MpiCollectives collectives(MPI_COMM_WORLD);
  const int rank = collectives.rank(), size = collectives.size();
  const ValueSet set = make_values();
  REQUIRE(set.values.size() == std::size_t(kValues));  // same on every rank: no collective skipped

  // The oracle: one ExactSum over every value in one process, and the closed form.
  std::vector<int> everything(kValues);
  std::iota(everything.begin(), everything.end(), 0);
  const std::array<ExactSum, 3> reference = accumulate(set, everything);
  CHECK(bits(reference[0].value()) == bits(set.total));
  CHECK(bits(reference[1].value()) == bits(set.denormal_total));
  CHECK(bits(reference[2].value()) == bits(-set.total));
  CHECK(set.denormal_total != 0.0);

  for (const Split split : {Split::round_robin, Split::blocks, Split::reversed_blocks,
                            Split::hashed, Split::all_on_last}) {
    DYNAMIC_SECTION(name_of(split) << " on " << size << " ranks") {
      const std::vector<int> mine = indices_of(split, rank, size);
      const std::int64_t held = collectives.sum(static_cast<std::int64_t>(mine.size()));
      CHECK(held == kValues);
      std::array<ExactSum, 3> sums = accumulate(set, mine);
      collectives.sum_exact(sums);
      for (int k = 0; k < 3; ++k) {
        INFO("accumulator " << k);
        CHECK(bits(sums[k].value()) == bits(reference[k].value()));
        CHECK(canonical_limbs(sums[k]) == canonical_limbs(reference[k]));
        CHECK(same_on_every_rank(bits(sums[k].value()), collectives.comm()));
      }
    }
  }
}

TEST_CASE("exact sums carry infinities and NaN from any rank", "[mpi][collectives][exact]") {
  MpiCollectives collectives(MPI_COMM_WORLD);
  const int rank = collectives.rank(), size = collectives.size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::array<ExactSum, 3> sums;
    sums[0].add(1.0);
    if (rank == size - 1) sums[0].add(kInf);  // +inf
    if (rank == 0) sums[1].add(kInf);
    if (rank == size - 1) sums[1].add(-kInf);  // inf - inf
    if (rank == size - 1) sums[2].add(std::nan(""));
    collectives.sum_exact(sums);
    CHECK(sums[0].value() == kInf);
    CHECK(std::isnan(sums[1].value()));
    CHECK(std::isnan(sums[2].value()));
  }
}

TEST_CASE("max, min, sum, sum_wrapping and any reduce over every rank", "[mpi][collectives]") {
  MpiCollectives collectives(MPI_COMM_WORLD);
  const int rank = collectives.rank(), size = collectives.size();
  int world_rank = -1;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
  CHECK(rank == world_rank);
  DYNAMIC_SECTION("on " << size << " ranks") {
    CHECK(collectives.max(1.5 * rank - 7.0) == 1.5 * (size - 1) - 7.0);
    CHECK(collectives.min(1.5 * rank - 7.0) == -7.0);
    CHECK(collectives.max(-1e-300 * (rank + 1)) == -1e-300);
    CHECK(collectives.min(rank == size - 1 ? 5e-324 : 1.0) == 5e-324);

    const std::int64_t big = std::int64_t{1} << 40;
    std::int64_t expected = 0;
    for (int r = 0; r < size; ++r) expected += big * (r + 1) - r;
    CHECK(collectives.sum(big * (rank + 1) - rank) == expected);
    CHECK(collectives.sum(rank == 0 ? -3 : 0) == -3);

    const std::uint64_t word = 0xF00DFACE12345678ULL;  // wraps past 2^64 from 2 ranks on
    std::uint64_t wrapped = 0;
    for (int r = 0; r < size; ++r) wrapped += word * std::uint64_t(r + 1);
    CHECK(collectives.sum_wrapping(word * std::uint64_t(rank + 1)) == wrapped);

    CHECK(collectives.any(rank == size - 1));
    CHECK_FALSE(collectives.any(false));
  }
}

TEST_CASE("a fault raised on one rank makes every rank throw that rank's message",
          "[mpi][collectives][faults]") {
  MpiCollectives collectives(MPI_COMM_WORLD);
  const int rank = collectives.rank(), size = collectives.size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    dem::core::FaultFlags none;
    CHECK_NOTHROW(collectives.throw_if_any(none));

    const int culprit = size - 1;
    dem::core::FaultFlags faults;
    if (rank == culprit) faults.raise("coincident pebbles of bodies ", 17, " and ", 42);
    const std::string expected = str("rank ", culprit, ": coincident pebbles of bodies 17 and 42");
    CHECK_THROWS_AS(collectives.throw_if_any(faults), dem::core::RuntimeFault);
    CHECK_THROWS_WITH(collectives.throw_if_any(faults), expected);

    // Two ranks at fault: everyone gets the lowest rank's message.
    dem::core::FaultFlags both;
    if (rank == 0) both.raise("pebble of body 3 through wall 'floor'");
    if (rank == culprit) both.raise("non-finite force on body 9");
    CHECK_THROWS_WITH(collectives.throw_if_any(both),
                      "rank 0: pebble of body 3 through wall 'floor'");
    CHECK_NOTHROW(collectives.throw_if_any(none));  // still in step after the throws
  }
}
