// What carries the Observer's points and the robots' flags in an in-process trial: the
// in-process boards, the UDP loopback network (observer.use_network), or datagram versions of
// the boards with injected faults. Internal to coop_trial.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "coop/behaviors/controller.hpp"
#include "coop/net/link.hpp"
#include "coop/observer/board.hpp"
#include "coop/platform_sim/backend.hpp"
#include "coop/platform_sim/faulty_links.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"
#include "coop/trial/record.hpp"

namespace coop::trial {

class TrialLinks {
 public:
  /// `link_seed` seeds the injected faults (unused without any). `world` must outlive this.
  TrialLinks(const sim::Scenario& placed, const sim::World& world, std::uint64_t link_seed);
  TrialLinks(const TrialLinks&) = delete;
  TrialLinks& operator=(const TrialLinks&) = delete;

  /// Robot `index`'s (scenario order) Observer feed and peer link.
  ObserverFeed* feed(std::size_t index);
  PeerLink* peer(std::size_t index);

  /// A new Observer frame's points, to every robot.
  void publish_frame(const ObserverPoints& points);
  /// A control tick. Over a faulty link the Observer's latest points are state too: sent again
  /// every tick, so a frame is lost only if every copy is (readers drop repeats by sequence).
  void control_tick(const ObserverPoints* latest);

  /// The record's per-link counters, all robots summed.
  void fill_counters(TrialRecord& record, const std::vector<Controller>& controllers) const;

 private:
  const sim::Scenario& sc_;
  observer::ObserverBoard board_;
  platform_sim::StatusBoard statuses_;
  std::unique_ptr<net::LoopbackNetwork> network_;
  std::unique_ptr<platform_sim::FaultyPeerNetwork> faulty_peers_;
  std::vector<std::unique_ptr<platform_sim::FaultyObserverFeed>> faulty_feeds_;
  std::vector<std::unique_ptr<platform_sim::SimPeerLink>> local_links_;
  std::uint64_t frames_ = 0;         ///< Observer frames published
  std::uint64_t control_ticks_ = 0;  ///< each robot publishes its flag once a tick
};

}  // namespace coop::trial
