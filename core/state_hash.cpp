#include "core/state_hash.hpp"

#include <bit>

#include "core/counter_rng.hpp"

namespace dem::core {
namespace {

// Streaming form of hash_words, so add_record needs no buffer.
class WordHasher {
 public:
  explicit WordHasher(std::size_t n) : state_(mix64(n ^ kInit)) {}
  void absorb(std::uint64_t word) { state_ = mix64(state_ ^ word) + kGolden; }
  std::uint64_t finish() const { return mix64(state_ ^ kFinal); }

 private:
  static constexpr std::uint64_t kInit = 0x6A09E667F3BCC909ULL;
  static constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  static constexpr std::uint64_t kFinal = 0xBB67AE8584CAA73BULL;
  std::uint64_t state_;
};

}  // namespace

std::uint64_t hash_words(const std::uint64_t* words, std::size_t n) {
  WordHasher hasher(n);
  for (std::size_t i = 0; i < n; ++i) hasher.absorb(words[i]);
  return hasher.finish();
}

void StateHash::add_record(Gid gid, std::span<const double> values) {
  WordHasher hasher(values.size() + 1);
  hasher.absorb(static_cast<std::uint64_t>(gid));
  for (const double v : values) hasher.absorb(std::bit_cast<std::uint64_t>(v));
  sum_ += hasher.finish();
  ++count_;
}

std::uint64_t StateHash::value() const {
  const std::uint64_t words[2] = {sum_, count_};
  return hash_words(words, 2);
}

std::string StateHash::hex() const {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string text(16, '0');
  std::uint64_t v = value();
  for (int i = 15; i >= 0; --i, v >>= 4) text[i] = kDigits[v & 0xF];
  return text;
}

}  // namespace dem::core
