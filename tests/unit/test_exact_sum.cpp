#include <algorithm>
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/exact_sum.hpp"

using dem::core::ExactSum;

namespace {

// Bitwise equality, so that -0.0 != +0.0 and a wrong last bit is caught.
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

double exact_sum(const std::vector<double>& values) {
  ExactSum acc;
  for (const double v : values) acc.add(v);
  return acc.value();
}

// Random doubles with random sign and biased exponent in [0, max_biased] (0: denormals).
std::vector<double> wide_values(std::size_t n, std::uint64_t seed, int max_biased = 2000) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> exponent(0, max_biased);
  std::vector<double> values(n);
  for (double& v : values) {
    const std::uint64_t bits = (rng() & ((std::uint64_t{1} << 52) - 1)) |
                               (static_cast<std::uint64_t>(exponent(rng)) << 52) |
                               (rng() & (std::uint64_t{1} << 63));
    v = std::bit_cast<double>(bits);
  }
  return values;
}

std::vector<std::int64_t> normalized_limbs(ExactSum acc) {
  acc.normalize();
  return {acc.limbs(), acc.limbs() + ExactSum::kLimbs};
}

}  // namespace

TEST_CASE("exact sum keeps small terms lost between huge ones", "[unit][exact]") {
  CHECK(exact_sum({1e308, 1.0, -1e308}) == 1.0);
  CHECK(exact_sum({1e308, 1e308, -1e308, -1e308, 1e-300}) == 1e-300);  // naive: inf - inf
  CHECK(exact_sum({DBL_MAX, DBL_MAX, -DBL_MAX}) == DBL_MAX);
  CHECK(exact_sum({DBL_MAX, DBL_MAX}) == std::numeric_limits<double>::infinity());
  CHECK(exact_sum({-DBL_MAX, -DBL_MAX}) == -std::numeric_limits<double>::infinity());
  CHECK(exact_sum({1e-320, 1e300, -1e300}) == 1e-320);

  std::vector<double> huge_then_ones{0x1p60};
  huge_then_ones.insert(huge_then_ones.end(), 1 << 20, 1.0);
  double naive = 0.0;
  for (const double v : huge_then_ones) naive += v;
  CHECK(naive == 0x1p60);  // the data really is adversarial for naive summation
  CHECK(exact_sum(huge_then_ones) == 0x1p60 + 0x1p20);
}

TEST_CASE("exact sum of terms that cancel is exact", "[unit][exact]") {
  std::vector<double> values = wide_values(50000, 3);
  const std::size_t n = values.size();
  for (std::size_t i = 0; i < n; ++i) values.push_back(-values[i]);
  std::mt19937_64 rng(4);
  std::shuffle(values.begin(), values.end(), rng);
  const double zero = exact_sum(values);
  CHECK(zero == 0.0);
  CHECK_FALSE(std::signbit(zero));
  values.push_back(3.5);
  std::shuffle(values.begin(), values.end(), rng);
  CHECK(exact_sum(values) == 3.5);
}

TEST_CASE("exact sum is bitwise identical for any permutation", "[unit][exact]") {
  std::vector<double> values = wide_values(100000, 11);
  ExactSum reference_acc;
  for (const double v : values) reference_acc.add(v);
  const double reference = reference_acc.value();
  const auto reference_limbs = normalized_limbs(reference_acc);
  REQUIRE(std::isfinite(reference));
  REQUIRE(reference != 0.0);
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(values.begin(), values.end(), rng);
    ExactSum acc;
    for (const double v : values) acc.add(v);
    CHECK(same_bits(acc.value(), reference));
    CHECK(normalized_limbs(acc) == reference_limbs);
  }
}

TEST_CASE("exact sum matches exact integer and long double references", "[unit][exact]") {
  // Multiples of 2^-30 below 2^15 in magnitude: the scaled sum is exact in int64, and one
  // int64 -> double conversion is correctly rounded, ties to even.
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<std::int64_t> scaled(-(std::int64_t{1} << 45),
                                                     std::int64_t{1} << 45);
  std::vector<double> values;
  std::int64_t scaled_total = 0;
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t k = scaled(rng);
    scaled_total += k;
    values.push_back(std::ldexp(static_cast<double>(k), -30));
  }
  CHECK(same_bits(exact_sum(values), std::ldexp(static_cast<double>(scaled_total), -30)));

  // Multiples of 2^-10 below 2^40: 1000 of them need at most 60 bits, exact in an x87 long double.
  if (LDBL_MANT_DIG >= 64) {
    std::uniform_int_distribution<std::int64_t> small(-(std::int64_t{1} << 50),
                                                      std::int64_t{1} << 50);
    std::vector<double> short_values;
    long double total = 0.0L;
    for (int i = 0; i < 1000; ++i) {
      short_values.push_back(std::ldexp(static_cast<double>(small(rng)), -10));
      total += short_values.back();
    }
    CHECK(same_bits(exact_sum(short_values), static_cast<double>(total)));
  }
}

TEST_CASE("exact sum of two terms equals the IEEE sum and recovers the two-sum error",
          "[unit][exact]") {
  std::mt19937_64 rng(31);
  std::uniform_int_distribution<int> exponent_gap(-60, 60);
  for (const double a : wide_values(20000, 32, 1900)) {
    // b: 53 random bits, within 2^60 of a in magnitude, either sign, so rounding matters.
    const int base = a == 0.0 ? 0 : std::ilogb(a);
    const double fraction = 1.0 + std::ldexp(static_cast<double>(rng() >> 12), -52);
    const double b =
        std::copysign(std::ldexp(fraction, base + exponent_gap(rng)), (rng() & 1) ? 1.0 : -1.0);
    const double s = a + b;
    const double bb = s - a;  // Knuth's TwoSum: a + b == s + err exactly
    const double err = (a - (s - bb)) + (b - bb);
    if (s == 0.0) continue;  // the sign of an exact zero is a convention, tested elsewhere
    CHECK(same_bits(exact_sum({a, b}), s));
    CHECK(same_bits(exact_sum({a, b, -s}), err == 0.0 ? 0.0 : err));
  }
}

TEST_CASE("exact sum rounds to nearest with ties to even", "[unit][exact]") {
  const double tiny = std::numeric_limits<double>::denorm_min();
  CHECK(same_bits(exact_sum({1.0, 0x1p-53}), 1.0));                            // tie, even is down
  CHECK(same_bits(exact_sum({1.0, 0x1p-52, 0x1p-53}), 1.0 + 0x1p-51));         // tie, even is up
  CHECK(same_bits(exact_sum({1.0, 0x1p-53, tiny}), 1.0 + 0x1p-52));            // just above a tie
  CHECK(same_bits(exact_sum({1.0, 0x1p-52, 0x1p-53, -tiny}), 1.0 + 0x1p-52));  // just below
  CHECK(same_bits(exact_sum({-1.0, -0x1p-53}), -1.0));
  CHECK(same_bits(exact_sum({-1.0, -0x1p-53, -tiny}), -(1.0 + 0x1p-52)));
  CHECK(same_bits(exact_sum({DBL_MAX, 0x1p970}), std::numeric_limits<double>::infinity()));
  CHECK(same_bits(exact_sum({DBL_MAX, 0x1p970, -tiny}), DBL_MAX));
}

TEST_CASE("exact sum is exact for denormals", "[unit][exact]") {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double largest_denormal = std::nextafter(DBL_MIN, 0.0);
  CHECK(same_bits(exact_sum({tiny, tiny, tiny}), 3 * tiny));
  CHECK(same_bits(exact_sum({largest_denormal, tiny}), DBL_MIN));
  CHECK(same_bits(exact_sum({DBL_MIN, -tiny}), largest_denormal));
  CHECK(same_bits(exact_sum({tiny, -tiny}), 0.0));
  CHECK(same_bits(exact_sum({1e-310, 2.5e-311, -3e-312}),
                  1e-310 + 2.5e-311 - 3e-312));  // exact in IEEE
  CHECK(same_bits(exact_sum({1e-300, tiny}), 1e-300));
  ExactSum many;
  for (int i = 0; i < 1000000; ++i) many.add(tiny);
  CHECK(same_bits(many.value(), 1000000 * tiny));
}

TEST_CASE("exact sum stays exact over many carry passes and beyond the double range",
          "[unit][exact]") {
  ExactSum acc;
  for (int i = 0; i < 100000; ++i) acc.add(DBL_MAX);
  CHECK(acc.value() == std::numeric_limits<double>::infinity());
  CHECK_FALSE(acc.has_non_finite());
  for (int i = 0; i < 99999; ++i) acc.add(-DBL_MAX);
  CHECK(same_bits(acc.value(), DBL_MAX));
  acc.add(-DBL_MAX);
  acc.add(-DBL_MAX);
  CHECK(same_bits(acc.value(), -DBL_MAX));

  ExactSum power;  // exactly 2^1038: only the top carry digit is non-zero
  for (int i = 0; i < 32768; ++i) power.add(0x1p1023);
  CHECK(power.value() == std::numeric_limits<double>::infinity());
  for (int i = 0; i < 32767; ++i) power.add(-0x1p1023);
  CHECK(same_bits(power.value(), 0x1p1023));
}

TEST_CASE("merging partial accumulators equals one accumulator", "[unit][exact]") {
  const std::vector<double> values = wide_values(100000, 41);
  ExactSum whole;
  for (const double v : values) whole.add(v);
  for (const std::size_t split :
       {std::size_t{0}, std::size_t{1}, std::size_t{777}, std::size_t{60000}}) {
    ExactSum first;
    ExactSum second;
    for (std::size_t i = 0; i < values.size(); ++i) (i < split ? first : second).add(values[i]);
    first += second;
    CHECK(same_bits(first.value(), whole.value()));
    CHECK(normalized_limbs(first) == normalized_limbs(whole));
  }
}

TEST_CASE("elementwise limb sums of normalized accumulators equal operator+=", "[unit][exact]") {
  const std::vector<double> values = wide_values(100000, 51);
  constexpr int kParts = 7;
  std::vector<ExactSum> parts(kParts);
  for (std::size_t i = 0; i < values.size(); ++i) parts[(i * i) % kParts].add(values[i]);
  ExactSum merged;
  ExactSum reduced;
  std::int64_t* out = reduced.limbs();
  for (ExactSum& part : parts) {
    merged += part;
    part.normalize();
    for (int j = 0; j < ExactSum::kLimbs; ++j) {
      const std::int64_t limb = part.limbs()[j];
      // Canonical range: 2^20 such arrays sum without int64 overflow.
      CHECK(std::abs(limb) < (std::int64_t{1} << 42));
      if (j < ExactSum::kDigits - 1) CHECK((limb >= 0 && limb < (std::int64_t{1} << 32)));
      out[j] += limb;
    }
  }
  CHECK(same_bits(reduced.value(), merged.value()));
  CHECK(normalized_limbs(reduced) == normalized_limbs(merged));
  for (int i = 0; i < 5000; ++i) {  // the reduced array must accept further terms
    reduced.add(values[i]);
    merged.add(values[i]);
  }
  CHECK(same_bits(reduced.value(), merged.value()));
}

TEST_CASE("non-finite terms set a flag and give the IEEE result", "[unit][exact]") {
  const double inf = std::numeric_limits<double>::infinity();
  ExactSum finite;
  finite.add(1.0);
  CHECK_FALSE(finite.has_non_finite());
  ExactSum positive;
  positive.add(1.0);
  positive.add(inf);
  CHECK(positive.has_non_finite());
  CHECK(positive.value() == inf);
  ExactSum negative;
  negative.add(-inf);
  CHECK(negative.value() == -inf);
  ExactSum both = positive;
  both += negative;
  CHECK(std::isnan(both.value()));
  ExactSum nan;
  nan.add(std::numeric_limits<double>::quiet_NaN());
  CHECK(nan.has_non_finite());
  CHECK(std::isnan(nan.value()));

  // The flag travels through an elementwise limb reduction.
  positive.normalize();
  finite.normalize();
  ExactSum reduced;
  for (int j = 0; j < ExactSum::kLimbs; ++j)
    reduced.limbs()[j] = positive.limbs()[j] + finite.limbs()[j];
  CHECK(reduced.has_non_finite());
  CHECK(reduced.value() == inf);

  // Flags that summed above 1 are clamped back, so repeated reductions cannot overflow them.
  for (int j = 0; j < ExactSum::kLimbs; ++j) reduced.limbs()[j] += positive.limbs()[j];
  REQUIRE(reduced.limbs()[ExactSum::kFlagPosInf] == 2);
  reduced.normalize();
  CHECK(reduced.limbs()[ExactSum::kFlagPosInf] == 1);
  CHECK(reduced.value() == inf);
}
