#include "trial_links.hpp"

#include <string>

#include "coop/trial/rng.hpp"

namespace coop::trial {

TrialLinks::TrialLinks(const sim::Scenario& sc, const sim::World& world, std::uint64_t link_seed)
    : sc_(sc) {
  std::vector<int> ids;
  for (const sim::RobotConfig& rc : sc.robots) ids.push_back(rc.id);
  if (sc.experiment.observer.use_network)
    network_ = std::make_unique<net::LoopbackNetwork>(ids, [&world] { return world.time_s(); });
  // Injected faults go on the UDP readers, or on datagram versions of the in-process boards.
  // Without faults the boards are used as they are, so the trial's bytes do not change.
  if (sc.link.active()) {
    if (network_) {
      network_->set_faults(sc.link, link_seed);
    } else {
      faulty_peers_ =
          std::make_unique<platform_sim::FaultyPeerNetwork>(ids, sc.link, link_seed, world);
      FaultRng feeds(derive_seed(link_seed, 1));
      for (std::size_t i = 0; i < ids.size(); ++i)
        faulty_feeds_.push_back(
            std::make_unique<platform_sim::FaultyObserverFeed>(sc.link, feeds.next(), world));
    }
  }
  if (!network_ && !faulty_peers_)
    for (int id : ids)
      local_links_.push_back(std::make_unique<platform_sim::SimPeerLink>(statuses_, world, id));
}

ObserverFeed* TrialLinks::feed(std::size_t i) {
  if (network_) return &network_->observer_feed(sc_.robots[i].id);
  if (faulty_peers_) return faulty_feeds_[i].get();
  return &board_;
}

PeerLink* TrialLinks::peer(std::size_t i) {
  if (network_) return &network_->peer_link(sc_.robots[i].id);
  if (faulty_peers_) return &faulty_peers_->link(sc_.robots[i].id);
  return local_links_[i].get();
}

void TrialLinks::publish_frame(const ObserverPoints& pts) {
  board_.publish(pts);
  if (network_) network_->publisher().publish(pts);
  for (auto& f : faulty_feeds_) f->deliver(pts);
  ++frames_;
}

void TrialLinks::control_tick(const ObserverPoints* latest) {
  if (sc_.link.active() && latest) {
    for (auto& f : faulty_feeds_) f->deliver(*latest);
    if (network_) network_->publisher().publish(*latest);
  }
  ++control_ticks_;
}

// The in-process boards (no faults, no UDP) deliver every frame and flag; with faults or UDP
// the links count what they did (with faults the Observer's points are also repeated each
// control tick: sent counts the repeats, received the new ones).
void TrialLinks::fill_counters(TrialRecord& rec, const std::vector<Controller>& controllers) const {
  LinkCounts obs, peer;
  const std::uint64_t peers = sc_.robots.size() - 1;
  for (std::size_t i = 0; i < sc_.robots.size(); ++i) {
    const int id = sc_.robots[i].id;
    if (network_) {
      const net::LinkStats& f = network_->observer_feed(id).stats();
      const net::NetPeerLink& l = network_->peer_link(id);
      obs += LinkCounts{network_->publisher().sent(), f.accepted, f.dropped(), 0};
      peer += LinkCounts{l.sent(), l.stats().accepted, l.stats().dropped(), 0};
    } else if (faulty_peers_) {
      obs += faulty_feeds_[i]->counters();
      peer += faulty_peers_->counters(id);
    } else {
      obs += LinkCounts{frames_, frames_, 0, 0};
      peer += LinkCounts{control_ticks_ * peers, control_ticks_ * peers, 0, 0};
    }
    for (const Transition& t : controllers[i].transitions())
      if (t.stimulus == std::string("observer stale")) ++obs.stale_stops;
    peer.stale_stops += static_cast<std::uint64_t>(controllers[i].peer_flags_expired());
  }
  rec.links_counted = true;
  rec.observer_link = obs;
  rec.peer_link = peer;
}

}  // namespace coop::trial
