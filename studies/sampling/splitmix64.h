#pragma once
// SplitMix64 (Steele, Lea and Flood 2014; the seeding generator of xoshiro): one step of the
// generator from state x, i.e. the finalizer applied to x + golden gamma. The one copy used to
// derive independent seeds from one study seed (bootstrap resamples, fit redraws, replicate data
// sets): SplitMix64(seed + kSplitMix64Gamma * k) is the k-th output of the generator seeded by seed.

#include <cstdint>

namespace famvr {

inline constexpr std::uint64_t kSplitMix64Gamma = 0x9E3779B97F4A7C15ull;

/// The output of SplitMix64 whose state before the step is x.
constexpr std::uint64_t SplitMix64(std::uint64_t x) {
  x += kSplitMix64Gamma;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// The k-th output (k = 0, 1, ...) of SplitMix64 seeded by `seed`.
constexpr std::uint64_t SplitMix64At(std::uint64_t seed, std::uint64_t k) {
  return SplitMix64(seed + kSplitMix64Gamma * k);
}

}  // namespace famvr
