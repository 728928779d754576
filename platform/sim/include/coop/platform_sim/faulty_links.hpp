// The simulated links with injected faults (scenario key `link`): the Observer's frames and the
// robots' status flags as datagrams on the world's clock, each lost, duplicated, held back or
// delayed by a seeded FaultyChannel. Readers keep the newest by sequence number, as the UDP link
// does. Without faults the trial uses the in-process boards instead (no datagrams at all).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "coop/platform/link_faults.hpp"
#include "coop/platform/robot.hpp"
#include "coop/sim/world.hpp"

namespace coop::platform_sim {

/// One robot's Observer feed behind a faulty link.
class FaultyObserverFeed final : public ObserverFeed {
 public:
  FaultyObserverFeed(const LinkFaults& faults, std::uint64_t seed, const sim::World& world)
      : channel_(faults, seed), world_(world) {}
  /// A frame the Observer sent to this robot.
  void deliver(const ObserverPoints& points);
  ObserverPoints latest() override;
  LinkCounts counters() const;

 private:
  FaultyChannel<ObserverPoints> channel_;
  const sim::World& world_;
  ObserverPoints latest_;
  LinkCounts counters_;
};

/// Every robot's status link, each flag a datagram to every peer. A robot sends its flag each
/// control tick (the flag is state repeated at the control rate, never a one-off event), so a
/// lost WAITING or INACTIVE is replaced by the next one.
class FaultyPeerNetwork {
 public:
  FaultyPeerNetwork(const std::vector<int>& robot_ids, const LinkFaults& faults, std::uint64_t seed,
                    const sim::World& world);
  PeerLink& link(int robot_id);
  LinkCounts counters(int robot_id) const;

 private:
  struct Flag {
    int sender = 0;
    Status status = Status::kInactive;
    std::uint64_t seq = 0;
    int votes = 0;
  };
  class Link final : public PeerLink {
   public:
    Link(FaultyPeerNetwork& net, int id, const LinkFaults& faults, std::uint64_t seed)
        : net_(net), id_(id), inbox_(faults, seed) {}
    void publish(Status own, int votes) override;
    std::vector<PeerStatus> peers() override;

    FaultyPeerNetwork& net_;
    int id_;
    FaultyChannel<Flag> inbox_;
    std::uint64_t seq_ = 0;
    std::map<int, std::pair<std::uint64_t, PeerStatus>> heard_;  // sender → (seq, flag)
    LinkCounts counters_;
  };
  const sim::World& world_;
  std::map<int, std::unique_ptr<Link>> links_;
};

}  // namespace coop::platform_sim
