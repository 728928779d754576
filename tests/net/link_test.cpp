// The UDP link over real loopback sockets (127.0.0.1): delivery, loss, duplication, reordering,
// garbage, a wrong key, replays, sender restarts, staleness, and several peers.
#include "coop/net/link.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "old_datagram.hpp"

namespace coop {
namespace net {
namespace {

Key key_a() {
  Key k;
  k.bytes.fill(0x5A);
  return k;
}

// Loopback delivery is practically immediate, but the kernel does not promise it: wait (in
// real time, bounded) for a condition instead of assuming. Not a timing assertion.
template <typename Pred>
bool eventually(Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

struct FakeClock {
  double now_s = 100.0;
  Clock fn() {
    return [this] { return now_s; };
  }
};

ObserverPoints frame(std::uint32_t seq, double stamp_s) {
  ObserverPoints p;
  p.seq = seq;
  p.stamp_s = stamp_s;
  p.marker_a = {10.0 + seq, 20.0, true};
  p.marker_b = {30.0, 40.0, true};
  p.goal = {500.0, 60.0, true};
  return p;
}

// Sends hand-made datagrams to a reader, as an attacker or a faulty network would.
struct Injector {
  UdpSocket socket{loopback()};
  Message status(std::uint16_t sender, std::uint32_t session, std::uint32_t seq, Status s) {
    Message m;
    m.type = PayloadType::kStatus;
    m.sender_id = sender;
    m.session = session;
    m.seq = seq;
    m.status = s;
    return m;
  }
  Message points(std::uint16_t sender, std::uint32_t session, std::uint32_t seq) {
    Message m;
    m.type = PayloadType::kObserverPoints;
    m.sender_id = sender;
    m.session = session;
    m.seq = seq;
    m.points = frame(seq, 0.0);
    return m;
  }
  void send(const Endpoint& to, const Message& m, const Key& key = key_a()) {
    send(to, encode(m, key));
  }
  void send(const Endpoint& to, const std::vector<std::uint8_t>& bytes) {
    ASSERT_TRUE(socket.send_to(to, bytes.data(), bytes.size()));
  }
};

TEST(NetObserverFeed, NothingReceivedIsSeqZeroAndInfinitelyOld) {
  FakeClock clock;
  NetObserverFeed feed(loopback(), key_a(), clock.fn());
  const ObserverPoints p = feed.latest();
  EXPECT_EQ(p.seq, 0u);
  EXPECT_TRUE(std::isinf(observer_age_s(p, clock.now_s)));
}

TEST(NetObserverFeed, PublisherToReaderStampsOnReaderClock) {
  FakeClock observer_clock, robot_clock;
  observer_clock.now_s = 5000.0;  // the two clocks are unrelated
  robot_clock.now_s = 12.0;
  NetObserverFeed feed(loopback(), key_a(), robot_clock.fn());
  ObserverPublisher pub({feed.local_endpoint()}, key_a(), observer_clock.fn());
  // Captured 40 ms before it is sent.
  EXPECT_EQ(pub.publish(frame(1, observer_clock.now_s - 0.040)), 1);
  ASSERT_TRUE(eventually([&] { return feed.latest().seq == 1; }));
  const ObserverPoints p = feed.latest();
  EXPECT_EQ(p.marker_a.x_px, 11.0);
  EXPECT_TRUE(p.goal.valid);
  EXPECT_NEAR(p.stamp_s, 12.0 - 0.040, 1e-6);
  EXPECT_NEAR(observer_age_s(p, 12.5), 0.540, 1e-6);
  EXPECT_EQ(feed.stats().accepted, 1u);
  EXPECT_EQ(feed.stats().dropped(), 0u);
}

TEST(ObserverPublisher, RepeatsTheLatestFrameWithItsCaptureStampWhenDue) {
  FakeClock observer_clock, robot_clock;
  NetObserverFeed feed(loopback(), key_a(), robot_clock.fn());
  ObserverPublisher pub({feed.local_endpoint()}, key_a(), observer_clock.fn());
  EXPECT_EQ(pub.repeat_if_due(0.05), 0);  // nothing published yet
  observer_clock.now_s = 10.0;
  robot_clock.now_s = 3.0;
  ASSERT_EQ(pub.publish(frame(1, 10.0)), 1);
  observer_clock.now_s = 10.04;
  EXPECT_EQ(pub.repeat_if_due(0.05), 0);  // not yet due
  observer_clock.now_s = 10.06;
  robot_clock.now_s = 3.06;
  EXPECT_EQ(pub.repeat_if_due(0.05), 1);
  EXPECT_EQ(pub.sent(), 2u);
  ASSERT_TRUE(eventually([&] {
    feed.poll();
    return feed.stats().accepted == 2;
  }));
  const ObserverPoints p = feed.latest();
  EXPECT_EQ(p.marker_a.x_px, 11.0);
  // The repeat says when the frame was captured, not when it was re-sent.
  EXPECT_NEAR(observer_age_s(p, 3.06), 0.06, 1e-6);
}

TEST(NetObserverFeed, LossDuplicationReorderingGarbageWrongKey) {
  FakeClock clock;
  NetObserverFeed feed(loopback(), key_a(), clock.fn());
  Injector inj;
  const Endpoint to = feed.local_endpoint();
  inj.send(to, inj.points(0, 1, 1));
  inj.send(to, inj.points(0, 1, 4));  // 2 and 3 lost: fine
  inj.send(to, inj.points(0, 1, 4));  // duplicate
  inj.send(to, inj.points(0, 1, 3));  // late, reordered: older than the latest
  inj.send(to, std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7});  // garbage
  Key wrong = key_a();
  wrong.bytes[0] ^= 1;
  inj.send(to, inj.points(0, 1, 9), wrong);             // wrong key
  inj.send(to, inj.status(3, 1, 10, Status::kActive));  // authentic but not Observer points
  ASSERT_TRUE(eventually([&] {
    feed.poll();
    return feed.stats().received == 7;
  }));
  const LinkStats& s = feed.stats();
  EXPECT_EQ(s.accepted, 2u);
  EXPECT_EQ(s.replayed, 2u);
  EXPECT_EQ(s.malformed, 1u);
  EXPECT_EQ(s.unauthenticated, 1u);
  EXPECT_EQ(s.ignored, 1u);
  EXPECT_EQ(feed.latest().seq, 4u);  // the newest authentic frame wins
}

TEST(NetObserverFeed, ReplayOfCapturedDatagramIsDroppedAndCounted) {
  FakeClock clock;
  NetObserverFeed feed(loopback(), key_a(), clock.fn());
  Injector inj;
  const auto captured = encode(inj.points(0, 7, 1), key_a());
  inj.send(feed.local_endpoint(), captured);
  inj.send(feed.local_endpoint(), inj.points(0, 7, 2));
  ASSERT_TRUE(eventually([&] { return feed.latest().seq == 2; }));
  clock.now_s += 0.5;  // replayed later, while the sender is still live
  inj.send(feed.local_endpoint(), captured);
  ASSERT_TRUE(eventually([&] {
    feed.poll();
    return feed.stats().received == 3;
  }));
  EXPECT_EQ(feed.stats().replayed, 1u);
  EXPECT_EQ(feed.latest().seq, 2u);
}

TEST(NetObserverFeed, RestartedSenderIsAdoptedAfterGraceButNotWhileLive) {
  FakeClock clock;
  NetObserverFeed feed(loopback(), key_a(), clock.fn(), /*restart_grace_s=*/1.0);
  Injector inj;
  const Endpoint to = feed.local_endpoint();
  inj.send(to, inj.points(0, 100, 50));
  ASSERT_TRUE(eventually([&] { return feed.latest().seq == 50; }));
  clock.now_s += 0.2;
  inj.send(to, inj.points(0, 200, 1));  // another session while the first is live: refused
  ASSERT_TRUE(eventually([&] {
    feed.poll();
    return feed.stats().received == 2;
  }));
  EXPECT_EQ(feed.stats().replayed, 1u);
  clock.now_s += 1.5;  // first session silent past the grace: a restart
  inj.send(to, inj.points(0, 200, 2));
  ASSERT_TRUE(eventually([&] { return feed.latest().seq == 2; }));
  EXPECT_EQ(feed.stats().accepted, 2u);
}

TEST(NetObserverFeed, SilentObserverAgesPastTheLimitThenFreshDataResets) {
  FakeClock obs, robot;
  NetObserverFeed feed(loopback(), key_a(), robot.fn());
  ObserverPublisher pub({feed.local_endpoint()}, key_a(), obs.fn());
  const double max_age_s = 0.3;
  for (int i = 1; i <= 30; ++i) {  // 30 Hz for one second
    pub.publish(frame(i, obs.now_s));
    ASSERT_TRUE(eventually([&] { return feed.latest().seq == static_cast<std::uint32_t>(i); }));
    EXPECT_LT(observer_age_s(feed.latest(), robot.now_s), max_age_s);
    obs.now_s += 1.0 / 30;
    robot.now_s += 1.0 / 30;
  }
  // The Observer goes silent: the age grows with the reader's clock alone.
  double stale_at = -1.0;
  for (int tick = 0; tick < 100 && stale_at < 0; ++tick) {
    robot.now_s += 0.02;
    if (observer_age_s(feed.latest(), robot.now_s) > max_age_s) stale_at = robot.now_s;
  }
  ASSERT_GT(stale_at, 0.0);
  pub.publish(frame(31, obs.now_s));
  ASSERT_TRUE(eventually([&] { return feed.latest().seq == 31; }));
  EXPECT_LT(observer_age_s(feed.latest(), robot.now_s), max_age_s);
}

TEST(NetPeerLink, StatusFlowsBothWaysAndHeartbeats) {
  FakeClock clock;
  NetPeerLink a(loopback(), {}, key_a(), 1, clock.fn(), 0.1);
  NetPeerLink b(loopback(), {}, key_a(), 2, clock.fn(), 0.1);
  a.add_peer(b.local_endpoint());
  b.add_peer(a.local_endpoint());
  a.publish(Status::kWaiting, 0);
  b.publish(Status::kActive, 0);
  ASSERT_TRUE(eventually([&] { return b.peers().size() == 1 && a.peers().size() == 1; }));
  EXPECT_EQ(b.peers()[0].robot_id, 1);
  EXPECT_EQ(b.peers()[0].status, Status::kWaiting);
  EXPECT_EQ(a.peers()[0].status, Status::kActive);
  EXPECT_EQ(a.peers()[0].stamp_s, clock.now_s);

  a.publish(Status::kWaiting, 0);  // unchanged, within the heartbeat: not resent
  clock.now_s += 0.15;
  a.publish(Status::kWaiting, 0);  // heartbeat due
  ASSERT_TRUE(eventually([&] { return b.peers()[0].stamp_s == clock.now_s; }));
  EXPECT_EQ(b.stats().accepted, 2u);
  a.publish(Status::kActive, 0);  // a change goes out at once
  ASSERT_TRUE(eventually([&] { return b.peers()[0].status == Status::kActive; }));
}

TEST(NetPeerLink, TheVoteTravelsWithTheFlagAndAChangedVoteGoesOutAtOnce) {
  FakeClock clock;
  NetPeerLink a(loopback(), {}, key_a(), 1, clock.fn(), 0.1);
  NetPeerLink b(loopback(), {}, key_a(), 2, clock.fn(), 0.1);
  a.add_peer(b.local_endpoint());
  a.publish(Status::kWaiting, 2);
  ASSERT_TRUE(eventually([&] { return b.peers().size() == 1; }));
  EXPECT_EQ(b.peers()[0].status, Status::kWaiting);
  EXPECT_EQ(b.peers()[0].votes, 2);
  a.publish(Status::kWaiting, 3);  // same flag, within the heartbeat, but a new count
  ASSERT_TRUE(eventually([&] { return b.peers()[0].votes == 3; }));
  a.publish(Status::kInactive, 0);  // leaving WAITING releases the vote
  ASSERT_TRUE(eventually([&] { return b.peers()[0].status == Status::kInactive; }));
  EXPECT_EQ(b.peers()[0].votes, 0);
  EXPECT_EQ(b.stats().accepted, 3u);
}

TEST(NetPeerLink, AnOldVersionPeerIsRejectedWithAClearMessage) {
  FakeClock clock;
  NetPeerLink link(loopback(), {}, key_a(), 1, clock.fn());
  UdpSocket old_peer(loopback());
  Message m;
  m.type = PayloadType::kStatus;
  m.sender_id = 7;
  m.session = 1;
  m.seq = 1;
  m.status = Status::kWaiting;
  const auto bytes = version_1_status(m, key_a());
  ASSERT_TRUE(old_peer.send_to(link.local_endpoint(), bytes.data(), bytes.size()));
  ASSERT_TRUE(eventually([&] {
    link.poll();
    return link.stats().received == 1;
  }));
  EXPECT_TRUE(link.peers().empty());  // never taken for a WAITING peer
  EXPECT_EQ(link.stats().wrong_version, 1u);
  EXPECT_EQ(link.stats().dropped(), 1u);
  EXPECT_NE(link.stats().wrong_version_message.find("version 1 from sender 7"), std::string::npos)
      << link.stats().wrong_version_message;
}

TEST(NetPeerLink, AnyNumberOfPeersAndOwnEchoIgnored) {
  FakeClock clock;
  std::vector<std::unique_ptr<NetPeerLink>> links;
  for (int id = 0; id < 4; ++id) {
    links.emplace_back(new NetPeerLink(loopback(), {}, key_a(), id, clock.fn()));
  }
  for (auto& from : links) {
    for (auto& to : links) from->add_peer(to->local_endpoint());  // including itself
  }
  for (int id = 0; id < 4; ++id) links[id]->publish(id % 2 ? Status::kActive : Status::kWaiting, 0);
  for (int id = 0; id < 4; ++id) {
    ASSERT_TRUE(eventually([&] { return links[id]->peers().size() == 3; })) << id;
    for (const PeerStatus& p : links[id]->peers()) {
      EXPECT_NE(p.robot_id, id);
      EXPECT_EQ(p.status, p.robot_id % 2 ? Status::kActive : Status::kWaiting);
    }
    EXPECT_EQ(links[id]->stats().ignored, 1u);  // its own echo
  }
}

TEST(NetPeerLink, ForgedStatusWithWrongKeyIsDropped) {
  FakeClock clock;
  NetPeerLink a(loopback(), {}, key_a(), 1, clock.fn());
  Injector inj;
  Key wrong;
  wrong.bytes.fill(1);
  inj.send(a.local_endpoint(), inj.status(2, 1, 1, Status::kActive), wrong);
  ASSERT_TRUE(eventually([&] {
    a.poll();
    return a.stats().received == 1;
  }));
  EXPECT_EQ(a.stats().unauthenticated, 1u);
  EXPECT_TRUE(a.peers().empty());
}

TEST(LoopbackNetwork, WiresPublisherFeedsAndPeers) {
  FakeClock clock;
  LoopbackNetwork net({0, 1}, clock.fn());
  net.publisher().publish(frame(5, clock.now_s));
  net.peer_link(0).publish(Status::kWaiting, 0);
  ASSERT_TRUE(eventually([&] {
    return net.observer_feed(0).latest().seq == 5 && net.observer_feed(1).latest().seq == 5 &&
           net.peer_link(1).peers().size() == 1;
  }));
  EXPECT_EQ(net.peer_link(1).peers()[0].robot_id, 0);
  EXPECT_TRUE(net.peer_link(0).peers().empty());
  EXPECT_THROW(net.observer_feed(7), std::out_of_range);
}

TEST(Endpoint, ParsesAndRejects) {
  const Endpoint e = parse_endpoint("192.168.1.20:4100");
  EXPECT_EQ(e.address, 0xC0A80114u);
  EXPECT_EQ(e.port, 4100);
  EXPECT_EQ(e.to_string(), "192.168.1.20:4100");
  EXPECT_EQ(parse_endpoint("localhost:9").address, 0x7F000001u);
  EXPECT_THROW(parse_endpoint("192.168.1.20"), NetError);
  EXPECT_THROW(parse_endpoint("1.2.3.4:70000"), NetError);
  EXPECT_THROW(parse_endpoint("1.2.3.4:x"), NetError);
}

}  // namespace
}  // namespace net
}  // namespace coop
