// The Observer–robot UDP link: the Observer host publishes its points every frame, each robot
// publishes its status flag to its peers. Non-blocking: readers drain their socket when asked
// for the latest value. C++14.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coop/net/datagram.hpp"
#include "coop/net/udp.hpp"
#include "coop/platform/link_faults.hpp"
#include "coop/platform/robot.hpp"

namespace coop {
namespace net {

/// A clock in seconds (monotonic on the robot; the simulation clock in the simulator).
using Clock = std::function<double()>;

/// What a reader did with the datagrams it received.
struct LinkStats {
  std::uint64_t received = 0;         ///< datagrams read from the socket
  std::uint64_t accepted = 0;         ///< authenticated, well-formed, newer than the latest
  std::uint64_t malformed = 0;        ///< bad size, magic, version, type or payload
  std::uint64_t unauthenticated = 0;  ///< HMAC mismatch (wrong key or tampered)
  std::uint64_t replayed = 0;  ///< sequence number not newer: duplicate, reordered or replayed
  std::uint64_t ignored = 0;   ///< authentic but not for this reader (other type, own echo)
  std::uint64_t lost = 0;      ///< lost by injected faults (set_faults), not counted in received
  std::uint64_t wrong_version = 0;    ///< authentic, but another datagram version (an old peer)
  std::string wrong_version_message;  ///< what the latest of those said (wrong_version_message)
  std::uint64_t dropped() const {
    return malformed + unauthenticated + replayed + ignored + lost + wrong_version;
  }
};

/// One datagram as the socket gave it.
struct Datagram {
  std::vector<std::uint8_t> bytes;
  Endpoint from;
};

/// Per-sender replay and reordering guard: accepts a datagram only if its sequence number is
/// newer than the latest accepted from that sender. A sender that restarts picks a new session;
/// the new session is adopted once the old one has been silent for `restart_grace_s`, so a
/// replayed old session cannot displace a live sender.
class ReplayFilter {
 public:
  explicit ReplayFilter(double restart_grace_s = 1.0) : grace_s_(restart_grace_s) {}
  bool accept(std::uint16_t sender, std::uint32_t session, std::uint32_t seq, double now_s);

 private:
  struct Latest {
    std::uint32_t session;
    std::uint32_t seq;
    double heard_s;
  };
  double grace_s_;
  std::map<std::uint16_t, Latest> latest_;
};

/// Reader of the Observer's points (implements ObserverFeed). `stamp_s` of the result is the
/// capture time on the READER's clock: receive time minus the capture age the publisher sent,
/// so `now − stamp_s` is the data's age and a silent Observer shows up as a growing age.
class NetObserverFeed : public ObserverFeed {
 public:
  NetObserverFeed(const Endpoint& bind, const Key& key, Clock clock, double restart_grace_s = 1.0);
  NetObserverFeed(const NetObserverFeed&) = delete;
  NetObserverFeed& operator=(const NetObserverFeed&) = delete;

  /// Drains the socket, then returns the newest points (seq 0 = nothing received yet).
  ObserverPoints latest() override;
  /// Drains the socket without returning anything.
  void poll();
  /// Ignores (and counts as ignored) datagrams from any other IPv4 address (host byte order).
  void accept_only_from(std::uint32_t address) {
    only_from_ = address;
    filter_source_ = true;
  }
  const LinkStats& stats() const { return stats_; }
  Endpoint local_endpoint() const { return socket_.local_endpoint(); }
  /// Injects seeded faults on what this reader receives (for tests; inactive faults: none).
  void set_faults(const LinkFaults& faults, std::uint64_t seed);

 private:
  UdpSocket socket_;
  std::unique_ptr<FaultyChannel<Datagram>> faults_;
  Key key_;
  Clock clock_;
  ReplayFilter filter_;
  LinkStats stats_;
  ObserverPoints latest_;
  bool filter_source_ = false;
  std::uint32_t only_from_ = 0;
};

/// The Observer host's sender: one datagram per frame to every destination (and, if asked,
/// repeats of the latest frame in between).
class ObserverPublisher {
 public:
  /// `clock` is the publisher's clock; points.stamp_s passed to publish() must be on it.
  ObserverPublisher(std::vector<Endpoint> destinations, const Key& key, Clock clock,
                    std::uint16_t sender_id = 0, const Endpoint& bind = Endpoint());
  ObserverPublisher(const ObserverPublisher&) = delete;
  ObserverPublisher& operator=(const ObserverPublisher&) = delete;

  void add_destination(const Endpoint& to) { destinations_.push_back(to); }
  /// Sends the frame's points (stamp_s = capture time on the publisher's clock). Returns the
  /// number of destinations the kernel accepted it for. Never blocks.
  int publish(const ObserverPoints& points);
  /// Sends the last published points again (same capture stamp, new sequence number) once
  /// `period_s` has passed since the last send: over a lossy link a lost frame is replaced
  /// before the robots' points grow stale. Returns 0 when nothing was due.
  int repeat_if_due(double period_s);
  std::uint32_t sent() const { return seq_; }

 private:
  int send(const ObserverPoints& points);

  UdpSocket socket_;
  std::vector<Endpoint> destinations_;
  Key key_;
  Clock clock_;
  std::uint16_t sender_id_;
  std::uint32_t session_;
  std::uint32_t seq_ = 0;
  ObserverPoints last_;
  bool have_last_ = false;
  double last_send_s_ = 0.0;
};

/// A robot's status link (implements PeerLink): sends its flag to every peer when it changes
/// and at least every `heartbeat_s`; remembers the latest flag heard from each peer, stamped
/// with the receive time on the reader's clock.
class NetPeerLink : public PeerLink {
 public:
  NetPeerLink(const Endpoint& bind, std::vector<Endpoint> peers, const Key& key, int own_id,
              Clock clock, double heartbeat_s = 0.1, double restart_grace_s = 1.0);
  NetPeerLink(const NetPeerLink&) = delete;
  NetPeerLink& operator=(const NetPeerLink&) = delete;

  void add_peer(const Endpoint& to) { peers_.push_back(to); }
  void publish(Status own, int votes) override;
  std::vector<PeerStatus> peers() override;
  void poll();
  const LinkStats& stats() const { return stats_; }
  Endpoint local_endpoint() const { return socket_.local_endpoint(); }
  /// Injects seeded faults on what this robot receives from its peers.
  void set_faults(const LinkFaults& faults, std::uint64_t seed);
  /// Status datagrams sent (one per peer per send).
  std::uint64_t sent() const { return sent_; }

 private:
  UdpSocket socket_;
  std::unique_ptr<FaultyChannel<Datagram>> faults_;
  std::vector<Endpoint> peers_;
  Key key_;
  int own_id_;
  Clock clock_;
  double heartbeat_s_;
  ReplayFilter filter_;
  LinkStats stats_;
  std::uint32_t session_;
  std::uint32_t seq_ = 0;
  std::uint64_t sent_ = 0;
  bool sent_once_ = false;
  Status last_sent_ = Status::kInactive;
  int last_votes_ = 0;
  double last_send_s_ = 0.0;
  std::map<int, PeerStatus> heard_;
};

/// Age of Observer points at `now_s` on the reader's clock; +infinity if none received yet.
double observer_age_s(const ObserverPoints& points, double now_s);

/// Everything a simulated trial needs to route the Observer and the status flags through real
/// UDP on 127.0.0.1: one publisher, and per robot an Observer feed and a peer link wired to
/// every other robot. All ports are ephemeral. Uses one clock (the simulation's).
class LoopbackNetwork {
 public:
  LoopbackNetwork(const std::vector<int>& robot_ids, Clock clock, const Key& key = random_key());
  ObserverPublisher& publisher() { return *publisher_; }
  /// Throws std::out_of_range for an unknown robot id.
  NetObserverFeed& observer_feed(int robot_id);
  NetPeerLink& peer_link(int robot_id);
  /// Injects the same faults on every reader (Observer feeds and peer links), seeded per reader.
  void set_faults(const LinkFaults& faults, std::uint64_t seed);

 private:
  std::unique_ptr<ObserverPublisher> publisher_;
  std::map<int, std::unique_ptr<NetObserverFeed>> feeds_;
  std::map<int, std::unique_ptr<NetPeerLink>> links_;
};

}  // namespace net
}  // namespace coop
