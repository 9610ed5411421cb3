// Exact, order-independent sum of doubles (a superaccumulator), for the global sums that feed
// the dynamics (DESIGN.md "Determinism"): the result is the exact sum correctly rounded once, so
// it is the same bits for any order of the terms and any split of them over ranks.
//
// Representation: the value is sum_i limb[i] * 2^(32 i - 1074), i < kDigits, a fixed-point
// integer that covers every finite double (lowest bit 2^-1074, the least denormal) with three
// spare digits on top for carries. Every double's 53-bit significand lands in two adjacent digits,
// so add() is a bit extraction and two integer additions. Canonical form (after normalize()):
// digits 0 .. kDigits-2 in [0, 2^32), the top digit signed and tiny (|top| <= adds * 2^-14 + 1
// since each term is below 2^1024 and the top digit weighs 2^1038). Between normalizations each
// add moves a digit by less than 2^52; normalizing every kAddsBetweenCarries adds keeps every
// digit below 2^62 in magnitude, so two accumulators can always be summed digit by digit.
//
// Non-finite terms are not summed; they set flags held in the last three limbs (+inf, -inf,
// NaN), which value() turns into the IEEE result (inf, -inf, NaN when both infinities or a NaN).
//
// MPI reduction (done by another module): normalize() each accumulator, MPI_SUM the kLimbs int64
// of limbs() elementwise (safe for up to 2^20 accumulators: digits stay below 2^52, flags below
// 2^20), and the summed array is again a valid accumulator of the union of all terms. Writing
// through the non-const limbs() makes the next add() normalize first. The budget counter is
// local bookkeeping, not part of the reduced data. An exactly zero sum gives +0.0.
#pragma once
#include <array>
#include <bit>
#include <cstdint>

namespace dem::core {

class ExactSum {
 public:
  static constexpr int kDigitBits = 32;
  static constexpr int kDigits = 67;  // 65 digits hold every double, 2 more hold carries
  static constexpr int kFlagPosInf = kDigits;
  static constexpr int kFlagNegInf = kDigits + 1;
  static constexpr int kFlagNaN = kDigits + 2;
  static constexpr int kLimbs = kDigits + 3;
  static constexpr int kAddsBetweenCarries = 1023;  // 2^32 + 1023 * 2^52 < 2^62

  ExactSum() { limbs_.fill(0); }

  void add(double x) {
    const auto bits = std::bit_cast<std::uint64_t>(x);
    const auto biased = static_cast<int>((bits >> 52) & 0x7FF);
    if (biased == 0x7FF) [[unlikely]] {
      record_non_finite(bits);
      return;
    }
    if (budget_ == 0) [[unlikely]]
      normalize();
    --budget_;
    // Denormals (biased == 0) have no hidden bit and the same scale as biased == 1.
    const int is_normal = biased != 0;
    const std::uint64_t mantissa =
        (bits & ((std::uint64_t{1} << 52) - 1)) | (static_cast<std::uint64_t>(is_normal) << 52);
    const int shift = biased - is_normal;  // position of the mantissa's lowest bit above 2^-1074
    const int digit = shift >> 5;
    const int offset = shift & 31;
    const auto low = static_cast<std::int64_t>(static_cast<std::uint32_t>(mantissa << offset));
    const auto high = static_cast<std::int64_t>(mantissa >> (kDigitBits - offset));
    const auto negative = -static_cast<std::int64_t>(bits >> 63);  // 0 or -1
    limbs_[digit] += (low ^ negative) - negative;
    limbs_[digit + 1] += (high ^ negative) - negative;
  }

  ExactSum& operator+=(const ExactSum& other);

  // The exact sum rounded to the nearest double, ties to even; +-inf when it is out of range.
  double value() const;

  bool has_non_finite() const {
    return limbs_[kFlagPosInf] != 0 || limbs_[kFlagNegInf] != 0 || limbs_[kFlagNaN] != 0;
  }

  // Carries every digit into [0, 2^32) (top digit signed) and clamps the flags to 0 or 1.
  void normalize();

  const std::int64_t* limbs() const { return limbs_.data(); }
  std::int64_t* limbs() {
    budget_ = 0;
    return limbs_.data();
  }

 private:
  void record_non_finite(std::uint64_t bits);

  std::array<std::int64_t, kLimbs> limbs_;
  int budget_ = kAddsBetweenCarries;  // adds left before a carry pass is needed
};

}  // namespace dem::core
