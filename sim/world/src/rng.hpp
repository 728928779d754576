// A small deterministic generator: the same seed gives the same numbers with any standard
// library (std:: distributions are implementation-defined, so they are not used).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "coop/platform/math.hpp"

namespace coop::sim::detail {

/// xoshiro256** with Box–Muller normals.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) {
    SplitMix64 sm(seed);  // expands one 64-bit seed into well-mixed words
    for (auto& w : s_) w = sm.next();
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in (0, 1]: never 0, so log() below is finite.
  double uniform01() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }

  /// Standard normal (Box–Muller; the second value of each pair is kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform01(), u2 = uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = kTwoPi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  const std::array<std::uint64_t, 4>& words() const { return s_; }
  bool has_spare() const { return has_spare_; }
  double spare() const { return spare_; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace coop::sim::detail
