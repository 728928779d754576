#include "coop/net/link.hpp"

#include <sodium.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace coop {
namespace net {
namespace {

std::uint32_t random_session() {
  if (sodium_init() < 0) throw std::runtime_error("libsodium failed to initialise");
  return randombytes_random();
}

std::int64_t to_us(double s) {
  return static_cast<std::int64_t>(std::llround(s * 1e6));
}

// Decodes and filters one datagram; calls `use` with an accepted message.
template <typename Use>
void handle(const Datagram& d, const Key& key, ReplayFilter& filter, LinkStats& stats, double now_s,
            PayloadType wanted, int own_id, const std::uint32_t* only_from, Use& use) {
  if (only_from && d.from.address != *only_from) {
    ++stats.ignored;
    return;
  }
  Message m;
  const DecodeResult r = d.bytes.size() > kMaxDatagramBytes
                             ? DecodeResult::kMalformed
                             : decode(d.bytes.data(), d.bytes.size(), key, &m);
  if (r == DecodeResult::kMalformed) {
    ++stats.malformed;
  } else if (r == DecodeResult::kUnauthenticated) {
    ++stats.unauthenticated;
  } else if (r == DecodeResult::kWrongVersion) {
    ++stats.wrong_version;
    stats.wrong_version_message = wrong_version_message(m);
  } else if (m.type != wanted || static_cast<int>(m.sender_id) == own_id) {
    ++stats.ignored;
  } else if (!filter.accept(m.sender_id, m.session, m.seq, now_s)) {
    ++stats.replayed;
  } else {
    ++stats.accepted;
    use(m);
  }
}

// Drains every pending datagram, decodes and filters it; calls `use` with accepted messages.
// Bounded so a flood cannot stall the control tick. With faults, what the socket gave passes
// through the faulty channel first (lost, duplicated, held back), as if the network did it.
template <typename Use>
void drain(UdpSocket& socket, FaultyChannel<Datagram>* faults, const Key& key, ReplayFilter& filter,
           LinkStats& stats, double now_s, PayloadType wanted, int own_id,
           const std::uint32_t* only_from, Use use) {
  std::uint8_t buf[kMaxDatagramBytes + 1];
  Datagram d;
  for (int i = 0; i < 1024; ++i) {
    const long n = socket.receive(buf, sizeof buf, &d.from);
    if (n < 0) break;
    ++stats.received;
    d.bytes.assign(buf, buf + n);
    if (faults) {
      faults->push(d, now_s);
    } else {
      handle(d, key, filter, stats, now_s, wanted, own_id, only_from, use);
    }
  }
  if (!faults) return;
  faults->release(now_s, [&](const Datagram& due) {
    handle(due, key, filter, stats, now_s, wanted, own_id, only_from, use);
  });
  stats.lost = faults->lost();
}

}  // namespace

bool ReplayFilter::accept(std::uint16_t sender, std::uint32_t session, std::uint32_t seq,
                          double now_s) {
  auto it = latest_.find(sender);
  if (it == latest_.end()) {
    latest_[sender] = Latest{session, seq, now_s};
    return true;
  }
  Latest& l = it->second;
  if (session != l.session) {
    if (now_s - l.heard_s < grace_s_) return false;  // live sender: a foreign session is a replay
    l = Latest{session, seq, now_s};
    return true;
  }
  if (seq <= l.seq) return false;
  l.seq = seq;
  l.heard_s = now_s;
  return true;
}

NetObserverFeed::NetObserverFeed(const Endpoint& bind, const Key& key, Clock clock,
                                 double restart_grace_s)
    : socket_(bind), key_(key), clock_(std::move(clock)), filter_(restart_grace_s) {}

void NetObserverFeed::poll() {
  const double now_s = clock_();
  drain(socket_, faults_.get(), key_, filter_, stats_, now_s, PayloadType::kObserverPoints, -1,
        filter_source_ ? &only_from_ : nullptr, [&](const Message& m) {
          latest_ = m.points;
          latest_.stamp_s = now_s - m.capture_age_us * 1e-6;
        });
}

void NetObserverFeed::set_faults(const LinkFaults& faults, std::uint64_t seed) {
  faults_.reset(faults.active() ? new FaultyChannel<Datagram>(faults, seed) : nullptr);
}

ObserverPoints NetObserverFeed::latest() {
  poll();
  return latest_;
}

ObserverPublisher::ObserverPublisher(std::vector<Endpoint> destinations, const Key& key,
                                     Clock clock, std::uint16_t sender_id, const Endpoint& bind)
    : socket_(bind),
      destinations_(std::move(destinations)),
      key_(key),
      clock_(std::move(clock)),
      sender_id_(sender_id),
      session_(random_session()) {}

int ObserverPublisher::publish(const ObserverPoints& points) {
  last_ = points;
  have_last_ = true;
  return send(points);
}

int ObserverPublisher::repeat_if_due(double period_s) {
  if (!have_last_ || clock_() - last_send_s_ < period_s) return 0;
  return send(last_);
}

int ObserverPublisher::send(const ObserverPoints& points) {
  Message m;
  m.type = PayloadType::kObserverPoints;
  m.sender_id = sender_id_;
  m.session = session_;
  m.seq = ++seq_;
  const double now_s = clock_();
  last_send_s_ = now_s;
  m.send_time_us = to_us(now_s);
  m.points = points;
  const double age_s = now_s - points.stamp_s;
  m.capture_age_us =
      age_s <= 0.0 ? 0u : static_cast<std::uint32_t>(std::llround(std::min(age_s, 4000.0) * 1e6));
  const std::vector<std::uint8_t> bytes = encode(m, key_);
  int ok = 0;
  for (const Endpoint& to : destinations_) ok += socket_.send_to(to, bytes.data(), bytes.size());
  return ok;
}

NetPeerLink::NetPeerLink(const Endpoint& bind, std::vector<Endpoint> peers, const Key& key,
                         int own_id, Clock clock, double heartbeat_s, double restart_grace_s)
    : socket_(bind),
      peers_(std::move(peers)),
      key_(key),
      own_id_(own_id),
      clock_(std::move(clock)),
      heartbeat_s_(heartbeat_s),
      filter_(restart_grace_s),
      session_(random_session()) {
  if (own_id < 0 || own_id > 0xFFFF) throw std::invalid_argument("robot id must be 0–65535");
}

void NetPeerLink::publish(Status own, int votes) {
  const double now_s = clock_();
  const bool same = own == last_sent_ && votes == last_votes_;
  if (sent_once_ && same && now_s - last_send_s_ < heartbeat_s_) return;
  Message m;
  m.type = PayloadType::kStatus;
  m.sender_id = static_cast<std::uint16_t>(own_id_);
  m.session = session_;
  m.seq = ++seq_;
  m.send_time_us = to_us(now_s);
  m.status = own;
  m.votes = static_cast<std::uint8_t>(std::max(0, std::min(votes, 255)));
  const std::vector<std::uint8_t> bytes = encode(m, key_);
  for (const Endpoint& to : peers_) {
    socket_.send_to(to, bytes.data(), bytes.size());
    ++sent_;
  }
  sent_once_ = true;
  last_sent_ = own;
  last_votes_ = votes;
  last_send_s_ = now_s;
}

void NetPeerLink::poll() {
  const double now_s = clock_();
  drain(socket_, faults_.get(), key_, filter_, stats_, now_s, PayloadType::kStatus, own_id_,
        nullptr, [&](const Message& m) {
          PeerStatus p;
          p.robot_id = m.sender_id;
          p.status = m.status;
          p.stamp_s = now_s;
          p.votes = m.votes;
          heard_[p.robot_id] = p;
        });
}

void NetPeerLink::set_faults(const LinkFaults& faults, std::uint64_t seed) {
  faults_.reset(faults.active() ? new FaultyChannel<Datagram>(faults, seed) : nullptr);
}

std::vector<PeerStatus> NetPeerLink::peers() {
  poll();
  std::vector<PeerStatus> out;
  out.reserve(heard_.size());
  for (const auto& kv : heard_) out.push_back(kv.second);
  return out;
}

double observer_age_s(const ObserverPoints& points, double now_s) {
  if (points.seq == 0) return std::numeric_limits<double>::infinity();
  return now_s - points.stamp_s;
}

LoopbackNetwork::LoopbackNetwork(const std::vector<int>& robot_ids, Clock clock, const Key& key) {
  publisher_.reset(new ObserverPublisher({}, key, clock, 0xFFFF, loopback()));
  for (int id : robot_ids) {
    feeds_[id].reset(new NetObserverFeed(loopback(), key, clock));
    publisher_->add_destination(feeds_[id]->local_endpoint());
    links_[id].reset(new NetPeerLink(loopback(), {}, key, id, clock));
  }
  for (auto& a : links_) {
    for (auto& b : links_) {
      if (a.first != b.first) a.second->add_peer(b.second->local_endpoint());
    }
  }
}

void LoopbackNetwork::set_faults(const LinkFaults& faults, std::uint64_t seed) {
  // One stream per reader, so adding a robot does not change another's losses.
  FaultRng streams(seed);
  for (auto& f : feeds_) f.second->set_faults(faults, streams.next());
  for (auto& l : links_) l.second->set_faults(faults, streams.next());
}

NetObserverFeed& LoopbackNetwork::observer_feed(int robot_id) {
  return *feeds_.at(robot_id);
}
NetPeerLink& LoopbackNetwork::peer_link(int robot_id) {
  return *links_.at(robot_id);
}

}  // namespace net
}  // namespace coop
