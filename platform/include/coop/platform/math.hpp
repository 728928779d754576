// The project's one copy of π and of its deterministic generator. C++14, header only, so the
// behaviours, the robot-side platform code and the simulator all share it.
#pragma once

#include <cstdint>

namespace coop {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kRadPerDeg = kPi / 180.0;

/// splitmix64 (Steele, Lea and Flood 2014): the same numbers on every compiler and standard
/// library (std:: distributions are implementation-defined, so they are not used).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }

 private:
  std::uint64_t state_;
};

/// The seed of stream `stream_id` of a base seed: the first splitmix64 word of
/// seed ^ (stream_id · 0xD1B54A32D192ED03). Different ids give unrelated seeds even when base
/// seeds are consecutive. Each caller documents its ids; changing one changes its results.
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream_id) {
  SplitMix64 mix(seed ^ (stream_id * 0xD1B54A32D192ED03ull));
  return mix.next();
}

}  // namespace coop
