// SPDX-License-Identifier: MIT
// Deterministic random numbers and seed derivation. Everything random in osil-bench draws from an osil::Rng
// whose seed is derived from a base seed and named labels, so a stream never depends on the standard
// library's distribution code (which differs between implementations) or on the order other streams ran.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace osil {

/// SplitMix64 finaliser: a bijective 64-bit mix.
inline uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// FNV-1a 64-bit hash of bytes; used for labels and checksums.
inline uint64_t fnv1a64(std::string_view bytes, uint64_t h = 0xCBF29CE484222325ull) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001B3ull;
  }
  return h;
}

/// 16 lowercase hex digits of a 64-bit hash: the form of every id, config hash and checksum in run files.
inline std::string hex64(uint64_t h) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[static_cast<size_t>(i)] = kDigits[h & 0xF];
  return s;
}

/// Derives an independent seed from a base seed, a label and up to three indices.
inline uint64_t derive_seed(uint64_t base, std::string_view label, uint64_t i = 0, uint64_t j = 0, uint64_t k = 0) {
  uint64_t h = mix64(base ^ fnv1a64(label));
  h = mix64(h ^ mix64(i + 1));
  h = mix64(h ^ mix64((j + 1) << 1));
  return mix64(h ^ mix64((k + 1) << 2));
}

/// xoshiro256** generator with explicit, portable distributions.
class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }
  void reseed(uint64_t seed) {
    for (auto& s : s_) {
      seed = mix64(seed);
      s = seed;
    }
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// The full generator state, for checkpoints.
  std::array<uint64_t, 4> state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  void set_state(const std::array<uint64_t, 4>& s) {
    for (int i = 0; i < 4; ++i) s_[i] = s[static_cast<size_t>(i)];
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool bernoulli(double p) { return uniform() < p; }
  /// Uniform integer in [0, n); n > 0. Lemire's nearly-divisionless rejection.
  uint64_t index(uint64_t n) {
    while (true) {
      const uint64_t x = next();
      const __uint128_t m = static_cast<__uint128_t>(x) * n;
      const uint64_t low = static_cast<uint64_t>(m);
      if (low >= n || low >= (-n) % n) return static_cast<uint64_t>(m >> 64);
    }
  }
  /// Fisher-Yates shuffle of a random-access container.
  template <class C>
  void shuffle(C& c) {
    for (size_t i = c.size(); i > 1; --i) {
      const size_t j = static_cast<size_t>(index(i));
      std::swap(c[i - 1], c[j]);
    }
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace osil
