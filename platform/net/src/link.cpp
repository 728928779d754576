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

// Drains every pending datagram, decodes and filters it; calls `use` with accepted messages.
// Bounded so a flood cannot stall the control tick.
template <typename Use>
void drain(UdpSocket& socket, const Key& key, ReplayFilter& filter, LinkStats& stats, double now_s,
           PayloadType wanted, int own_id, const std::uint32_t* only_from, Use use) {
  std::uint8_t buf[kMaxDatagramBytes + 1];
  for (int i = 0; i < 1024; ++i) {
    Endpoint from;
    const long n = socket.receive(buf, sizeof buf, &from);
    if (n < 0) return;
    ++stats.received;
    if (only_from && from.address != *only_from) {
      ++stats.ignored;
      continue;
    }
    Message m;
    const std::size_t size = static_cast<std::size_t>(n);
    const DecodeResult r =
        size > kMaxDatagramBytes ? DecodeResult::kMalformed : decode(buf, size, key, &m);
    if (r == DecodeResult::kMalformed) {
      ++stats.malformed;
    } else if (r == DecodeResult::kUnauthenticated) {
      ++stats.unauthenticated;
    } else if (m.type != wanted || static_cast<int>(m.sender_id) == own_id) {
      ++stats.ignored;
    } else if (!filter.accept(m.sender_id, m.session, m.seq, now_s)) {
      ++stats.replayed;
    } else {
      ++stats.accepted;
      use(m);
    }
  }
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
  drain(socket_, key_, filter_, stats_, now_s, PayloadType::kObserverPoints, -1,
        filter_source_ ? &only_from_ : nullptr, [&](const Message& m) {
          latest_ = m.points;
          latest_.stamp_s = now_s - m.capture_age_us * 1e-6;
        });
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
  Message m;
  m.type = PayloadType::kObserverPoints;
  m.sender_id = sender_id_;
  m.session = session_;
  m.seq = ++seq_;
  const double now_s = clock_();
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

void NetPeerLink::publish(Status own) {
  const double now_s = clock_();
  if (sent_once_ && own == last_sent_ && now_s - last_send_s_ < heartbeat_s_) return;
  Message m;
  m.type = PayloadType::kStatus;
  m.sender_id = static_cast<std::uint16_t>(own_id_);
  m.session = session_;
  m.seq = ++seq_;
  m.send_time_us = to_us(now_s);
  m.status = own;
  const std::vector<std::uint8_t> bytes = encode(m, key_);
  for (const Endpoint& to : peers_) socket_.send_to(to, bytes.data(), bytes.size());
  sent_once_ = true;
  last_sent_ = own;
  last_send_s_ = now_s;
}

void NetPeerLink::poll() {
  const double now_s = clock_();
  drain(socket_, key_, filter_, stats_, now_s, PayloadType::kStatus, own_id_, nullptr,
        [&](const Message& m) {
          PeerStatus p;
          p.robot_id = m.sender_id;
          p.status = m.status;
          p.stamp_s = now_s;
          heard_[p.robot_id] = p;
        });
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

NetObserverFeed& LoopbackNetwork::observer_feed(int robot_id) {
  return *feeds_.at(robot_id);
}
NetPeerLink& LoopbackNetwork::peer_link(int robot_id) {
  return *links_.at(robot_id);
}

}  // namespace net
}  // namespace coop
