#include "core/exact_sum.hpp"

#include <cmath>
#include <limits>

namespace dem::core {
namespace {

using Digits = std::array<std::int64_t, ExactSum::kLimbs>;
constexpr std::int64_t kDigitMask = (std::int64_t{1} << ExactSum::kDigitBits) - 1;
constexpr int kLowestExponent = -1074;  // weight of bit 0 of digit 0
constexpr int kMantissaBits = 53;

// Carry propagation: digits below the top into [0, 2^32), the remainder into the top digit.
// Arithmetic right shift is floor division in C++20, so this works for negative digits too.
void carry(Digits& digits) {
  std::int64_t carry_in = 0;
  for (int i = 0; i < ExactSum::kDigits - 1; ++i) {
    const std::int64_t v = digits[i] + carry_in;
    digits[i] = v & kDigitMask;
    carry_in = v >> ExactSum::kDigitBits;
  }
  digits[ExactSum::kDigits - 1] += carry_in;
}

// Bits [lo, lo + 64) of a non-negative canonical magnitude; bits below 0 read as zero.
std::uint64_t window(const Digits& digits, int lo) {
  std::uint64_t w = 0;
  for (int k = lo >> 5; k * ExactSum::kDigitBits < lo + 64; ++k) {
    if (k < 0 || k >= ExactSum::kDigits) continue;
    const int shift = k * ExactSum::kDigitBits - lo;  // in (-32, 64)
    const auto d = static_cast<std::uint64_t>(digits[k]);
    w |= shift >= 0 ? d << shift : d >> -shift;
  }
  return w;
}

// Whether any bit below position lo is set.
bool any_below(const Digits& digits, int lo) {
  if (lo <= 0) return false;
  const int k = lo >> 5;
  const std::int64_t partial_mask = (std::int64_t{1} << (lo & 31)) - 1;
  if (k < ExactSum::kDigits && (digits[k] & partial_mask) != 0) return true;
  for (int i = 0; i < k && i < ExactSum::kDigits; ++i)
    if (digits[i] != 0) return true;
  return false;
}

// Rounds a non-negative canonical magnitude (top digit >= 0) to the nearest double.
double round_magnitude(const Digits& digits) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (digits[ExactSum::kDigits - 1] != 0) return kInf;  // >= 2^1038
  int top = ExactSum::kDigits - 2;
  while (top >= 0 && digits[top] == 0) --top;
  if (top < 0) return 0.0;
  const int high_bit =
      top * ExactSum::kDigitBits + (63 - std::countl_zero(static_cast<std::uint64_t>(digits[top])));
  if (high_bit < kMantissaBits) {
    // Below 2^-1021: an integer multiple of 2^-1074 under 2^53, exactly representable.
    const std::uint64_t w = window(digits, 0);
    return std::ldexp(static_cast<double>(w), kLowestExponent);
  }
  const int lo = high_bit - 63;
  const std::uint64_t w = window(digits, lo);  // bit 63 is the leading one
  std::uint64_t mantissa = w >> 11;
  const bool round_bit = ((w >> 10) & 1) != 0;
  const bool sticky = (w & 0x3FF) != 0 || any_below(digits, lo);
  int exponent = high_bit - (kMantissaBits - 1) + kLowestExponent;  // weight of mantissa bit 0
  if (round_bit && (sticky || (mantissa & 1) != 0)) {
    ++mantissa;
    if (mantissa == (std::uint64_t{1} << kMantissaBits)) {
      mantissa >>= 1;
      ++exponent;
    }
  }
  if (exponent + kMantissaBits - 1 > std::numeric_limits<double>::max_exponent - 1) return kInf;
  return std::ldexp(static_cast<double>(mantissa), exponent);
}

}  // namespace

void ExactSum::normalize() {
  carry(limbs_);
  for (int i = kFlagPosInf; i < kLimbs; ++i) limbs_[i] = limbs_[i] != 0 ? 1 : 0;
  budget_ = kAddsBetweenCarries;
}

ExactSum& ExactSum::operator+=(const ExactSum& other) {
  // Both sides' digits are below 2^62 in magnitude (see the header), so the sum cannot overflow.
  for (int i = 0; i < kLimbs; ++i) limbs_[i] += other.limbs_[i];
  normalize();
  return *this;
}

double ExactSum::value() const {
  const bool pos_inf = limbs_[kFlagPosInf] != 0;
  const bool neg_inf = limbs_[kFlagNegInf] != 0;
  if (limbs_[kFlagNaN] != 0 || (pos_inf && neg_inf))
    return std::numeric_limits<double>::quiet_NaN();
  if (pos_inf) return std::numeric_limits<double>::infinity();
  if (neg_inf) return -std::numeric_limits<double>::infinity();

  Digits digits = limbs_;
  carry(digits);
  const bool negative = digits[kDigits - 1] < 0;
  if (negative) {
    for (int i = 0; i < kDigits; ++i) digits[i] = -digits[i];
    carry(digits);
  }
  const double magnitude = round_magnitude(digits);
  return negative ? -magnitude : magnitude;
}

void ExactSum::record_non_finite(std::uint64_t bits) {
  if ((bits & ((std::uint64_t{1} << 52) - 1)) != 0)
    limbs_[kFlagNaN] = 1;
  else if ((bits >> 63) != 0)
    limbs_[kFlagNegInf] = 1;
  else
    limbs_[kFlagPosInf] = 1;
}

}  // namespace dem::core
