// Seeded datagram faults for testing the links: loss, duplication, reordering and delay. They
// act where a reader takes datagrams in, so one model serves the UDP link (under the socket's
// receive) and the simulated links, and a seed makes a trial repeat exactly. C++14.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "coop/platform/math.hpp"

namespace coop {

/// What a faulty link does to each datagram. All zero (the default): a perfect link.
struct LinkFaults {
  double loss = 0.0;       ///< probability each copy is lost, [0, 1)
  double duplicate = 0.0;  ///< probability a datagram arrives twice, [0, 1]
  double reorder = 0.0;  ///< probability it is held back reorder_hold_s, so later ones overtake it
  double delay_s = 0.0;  ///< every datagram arrives this much later, seconds
  double reorder_hold_s = 0.2;  ///< extra delay of a reordered datagram, seconds
  bool active() const { return loss > 0.0 || duplicate > 0.0 || reorder > 0.0 || delay_s > 0.0; }
};

/// What a link did, for records and logs. `stale_stops` counts the times the reader stopped
/// trusting the link's data because it grew too old (an Observer-stale stop, a peer flag that
/// expired).
struct LinkCounts {
  std::uint64_t sent = 0;      ///< datagrams put on the link
  std::uint64_t received = 0;  ///< datagrams the reader accepted (authentic, newer than the last)
  std::uint64_t dropped = 0;   ///< lost by the link, or rejected (duplicate, reordered, malformed)
  std::uint64_t stale_stops = 0;
  LinkCounts& operator+=(const LinkCounts& o) {
    sent += o.sent;
    received += o.received;
    dropped += o.dropped;
    stale_stops += o.stale_stops;
    return *this;
  }
};

/// The faults' generator: the same numbers on every platform (std distributions are not).
using FaultRng = SplitMix64;

/// A link with faults: push() what arrived, release() what is due, in order of due time (ties
/// in arrival order). Loss, duplication, reordering and delay are drawn per datagram from the
/// seed, so the same arrivals at the same times give the same deliveries.
template <typename T>
class FaultyChannel {
 public:
  static constexpr std::size_t kMaxPending = 4096;

  FaultyChannel(const LinkFaults& faults, std::uint64_t seed) : faults_(faults), rng_(seed) {}

  void push(const T& item, double now_s) {
    const int copies = rng_.uniform() < faults_.duplicate ? 2 : 1;
    for (int c = 0; c < copies; ++c) {
      // A full queue loses the datagram: a long delay cannot grow memory without bound.
      if (rng_.uniform() < faults_.loss || pending_.size() >= kMaxPending) {
        ++lost_;
        continue;
      }
      double due = now_s + faults_.delay_s;
      if (rng_.uniform() < faults_.reorder) due += faults_.reorder_hold_s;
      pending_.push_back(Pending{due, order_++, item});
    }
  }

  /// Calls `use(item)` for every datagram due by `now_s`, earliest first.
  template <typename Use>
  void release(double now_s, Use use) {
    for (;;) {
      std::size_t best = pending_.size();
      for (std::size_t i = 0; i < pending_.size(); ++i) {
        if (pending_[i].due_s > now_s) continue;
        if (best == pending_.size() || pending_[i].due_s < pending_[best].due_s ||
            (pending_[i].due_s == pending_[best].due_s &&
             pending_[i].order < pending_[best].order)) {
          best = i;
        }
      }
      if (best == pending_.size()) return;
      T item = std::move(pending_[best].item);
      pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(best));
      use(item);
    }
  }

  /// Copies the link lost (never delivered).
  std::uint64_t lost() const { return lost_; }

 private:
  struct Pending {
    double due_s;
    std::uint64_t order;
    T item;
  };
  LinkFaults faults_;
  FaultRng rng_;
  std::vector<Pending> pending_;
  std::uint64_t order_ = 0;
  std::uint64_t lost_ = 0;
};

}  // namespace coop
