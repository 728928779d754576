// A small deterministic generator for per-trial randomisation. std:: distributions differ between
// standard libraries; this gives the same numbers everywhere (SplitMix64, Steele et al. 2014).
#pragma once

#include <cstdint>

namespace coop::trial {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next_u64() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi]; lo == hi gives lo exactly.
  double uniform(double lo, double hi) { return lo == hi ? lo : lo + (hi - lo) * uniform01(); }

 private:
  std::uint64_t state_;
};

/// Mixes a base seed and a stream number into an independent seed (for the world, the
/// controllers, the renderer), so streams do not overlap when trial seeds are consecutive.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  Rng r(seed ^ (0xD1B54A32D192ED03ull * (stream + 1)));
  return r.next_u64();
}

}  // namespace coop::trial
