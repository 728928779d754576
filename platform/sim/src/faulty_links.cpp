#include "coop/platform_sim/faulty_links.hpp"

namespace coop::platform_sim {

void FaultyObserverFeed::deliver(const ObserverPoints& points) {
  ++counters_.sent;
  channel_.push(points, world_.time_s());
}

ObserverPoints FaultyObserverFeed::latest() {
  channel_.release(world_.time_s(), [this](const ObserverPoints& p) {
    if (p.seq > latest_.seq) {
      latest_ = p;
      ++counters_.received;
    } else {
      ++counters_.dropped;  // a duplicate, or overtaken by a newer frame
    }
  });
  return latest_;
}

LinkCounts FaultyObserverFeed::counters() const {
  LinkCounts c = counters_;
  c.dropped += channel_.lost();
  return c;
}

FaultyPeerNetwork::FaultyPeerNetwork(const std::vector<int>& robot_ids, const LinkFaults& faults,
                                     std::uint64_t seed, const sim::World& world)
    : world_(world) {
  FaultRng streams(seed);  // one stream per reader
  for (int id : robot_ids) links_[id] = std::make_unique<Link>(*this, id, faults, streams.next());
}

PeerLink& FaultyPeerNetwork::link(int robot_id) {
  return *links_.at(robot_id);
}

LinkCounts FaultyPeerNetwork::counters(int robot_id) const {
  const Link& l = *links_.at(robot_id);
  LinkCounts c = l.counters_;
  c.dropped += l.inbox_.lost();
  return c;
}

void FaultyPeerNetwork::Link::publish(Status own, int votes) {
  const Flag flag{id_, own, ++seq_, votes};
  for (auto& [id, peer] : net_.links_) {
    if (id == id_) continue;
    peer->inbox_.push(flag, net_.world_.time_s());
    ++counters_.sent;
  }
}

std::vector<PeerStatus> FaultyPeerNetwork::Link::peers() {
  const double now_s = net_.world_.time_s();
  inbox_.release(now_s, [&](const Flag& f) {
    auto it = heard_.find(f.sender);
    if (it != heard_.end() && f.seq <= it->second.first) {
      ++counters_.dropped;  // a duplicate, or overtaken by a newer flag
      return;
    }
    ++counters_.received;
    // Stamped with the receive time, as the UDP link does: the age says how long it was silent.
    heard_[f.sender] = {f.seq, PeerStatus{f.sender, f.status, now_s, f.votes}};
  });
  std::vector<PeerStatus> out;
  for (const auto& [id, entry] : heard_) out.push_back(entry.second);
  return out;
}

}  // namespace coop::platform_sim
