// Counter-based random numbers (DESIGN.md "Determinism"): every draw is a pure function of the
// key (seed, purpose, id, counter), so it does not depend on call order, thread or rank count,
// and nothing needs to be checkpointed beyond the seed and the counters the caller keeps.
// `id` is normally a global body id or a cell index of a grid fixed by the config; `purpose`
// separates streams used for different things (kPurpose*), so adding draws to one never shifts
// another.
//
// Mixing: the four words are absorbed one after another into a 64-bit state, each followed by a
// bijective avalanche mix (the splitmix64 finalizer, Steele, Lea & Flood, OOPSLA 2014). For a
// fixed prefix the map from the last word to the output is a bijection, so distinct counters of
// one stream never collide. Statistical quality, not cryptographic strength, is the goal.
//
// counter_normal uses the two counters 2c and 2c+1 of its stream (Box-Muller, cosine branch);
// do not draw counter_uniform from the same (purpose, id) with those counters. It calls
// std::log/std::cos, so its bits are reproducible for a given binary and libm, on any rank count.
#pragma once
#include <cmath>
#include <cstdint>
#include <numbers>

namespace dem::core {

constexpr std::uint64_t kPurposePacking = 1;
constexpr std::uint64_t kPurposeVelocity = 2;
constexpr std::uint64_t kPurposeOrientation = 3;
constexpr std::uint64_t kPurposeJitter = 4;
constexpr std::uint64_t kPurposeParticleShape = 0x5348415045ULL;  // "SHAPE": core/particle_shape

// Bijective 64-bit avalanche mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t counter_bits(std::uint64_t seed, std::uint64_t purpose, std::uint64_t id,
                                     std::uint64_t counter) {
  // Distinct odd offsets per position keep an all-zero key away from the mix's fixed point 0.
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  std::uint64_t state = mix64(seed + kGolden);
  state = mix64(state ^ (purpose + 2 * kGolden));
  state = mix64(state ^ (id + 3 * kGolden));
  return mix64(state ^ (counter + 4 * kGolden));
}

// Uniform in [0, 1) with 53 random bits (a multiple of 2^-53).
constexpr double counter_uniform(std::uint64_t seed, std::uint64_t purpose, std::uint64_t id,
                                 std::uint64_t counter) {
  return static_cast<double>(counter_bits(seed, purpose, id, counter) >> 11) * 0x1.0p-53;
}

// Standard normal from the uniforms at counters 2c and 2c+1.
inline double counter_normal(std::uint64_t seed, std::uint64_t purpose, std::uint64_t id,
                             std::uint64_t counter) {
  const double u1 = 1.0 - counter_uniform(seed, purpose, id, 2 * counter);  // (0, 1]: log finite
  const double u2 = counter_uniform(seed, purpose, id, 2 * counter + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace dem::core
