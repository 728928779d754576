// The per-trial generator and the trial's seed streams (coop/platform/math.hpp holds both).
#pragma once

#include <cstdint>

#include "coop/platform/math.hpp"

namespace coop::trial {

/// SplitMix64 with the trial's draw helpers.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}

  std::uint64_t next_u64() { return gen_.next(); }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform01() { return gen_.uniform(); }

  /// Uniform in [lo, hi]; lo == hi gives lo exactly.
  double uniform(double lo, double hi) { return lo == hi ? lo : lo + (hi - lo) * uniform01(); }

 private:
  SplitMix64 gen_;
};

/// The seed of one of the trial's parts (the world, the controllers, the renderer; `stream` is
/// a `Stream` value) from the trial seed: coop::stream_seed with id stream + 1, so part 0 does
/// not get seed ^ 0. The world splits its own seed with ids 1 and 2 in the same way.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return stream_seed(seed, stream + 1);
}

}  // namespace coop::trial
