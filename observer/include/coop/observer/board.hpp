// The in-process stimulus board: the Observer overwrites, robots read the latest.
#pragma once

#include <cstdint>
#include <mutex>

#include "coop/platform/robot.hpp"

namespace coop::observer {

/// Latest value wins; nothing is queued, nothing is predicted. Safe to use from any number of
/// threads: the mutex is held only for a copy, so a reader never waits on the Observer's work.
class ObserverBoard final : public ObserverFeed {
 public:
  /// Replaces what is on the board. A points.seq of 0 gets the board's next sequence number
  /// (previous + 1); a non-zero seq (the Observer's frame number) is kept as given.
  void publish(const ObserverPoints& points);

  /// The latest points; seq 0 and nothing valid before the first publish.
  ObserverPoints latest() override;

  /// Sequence number of the latest points (0 before the first publish).
  std::uint32_t seq() const;

  /// Number of publish() calls so far.
  std::uint64_t publications() const;

 private:
  mutable std::mutex mutex_;
  ObserverPoints points_;
  std::uint64_t publications_ = 0;
};

}  // namespace coop::observer
