// Injected link faults: the seeded channel's loss, duplication, reordering and delay, and the
// UDP readers with faults under their socket (issue 16).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "coop/net/link.hpp"
#include "coop/platform/link_faults.hpp"

namespace coop {
namespace {

std::vector<int> deliveries(const LinkFaults& faults, std::uint64_t seed, int n) {
  FaultyChannel<int> channel(faults, seed);
  std::vector<int> out;
  for (int i = 0; i < n; ++i) {
    channel.push(i, 0.01 * i);
    channel.release(0.01 * i, [&](int v) { out.push_back(v); });
  }
  channel.release(1e9, [&](int v) { out.push_back(v); });
  return out;
}

TEST(FaultyChannel, LossIsSeededAndNearItsRate) {
  LinkFaults f;
  f.loss = 0.3;
  const std::vector<int> a = deliveries(f, 5, 10000), b = deliveries(f, 5, 10000);
  EXPECT_EQ(a, b);  // same seed, same losses
  EXPECT_NE(a, deliveries(f, 6, 10000));
  EXPECT_NEAR(a.size(), 7000.0, 150.0);  // ±4.6 SD of a binomial(10000, 0.7)
}

TEST(FaultyChannel, DuplicationReorderingAndDelay) {
  LinkFaults dup;
  dup.duplicate = 1.0;
  EXPECT_EQ(deliveries(dup, 1, 10),
            (std::vector<int>{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9}));
  // Every datagram held back 0.025 s: each arrives after the next two were sent, in order.
  LinkFaults late;
  late.delay_s = 0.025;
  FaultyChannel<int> channel(late, 1);
  std::vector<int> got;
  channel.push(1, 0.0);
  channel.release(0.02, [&](int v) { got.push_back(v); });
  EXPECT_TRUE(got.empty());
  channel.release(0.025, [&](int v) { got.push_back(v); });
  EXPECT_EQ(got, std::vector<int>{1});
  // Reordered datagrams are overtaken by later ones.
  LinkFaults shuffle;
  shuffle.reorder = 0.5;
  shuffle.reorder_hold_s = 0.05;
  const std::vector<int> order = deliveries(shuffle, 3, 200);
  ASSERT_EQ(order.size(), 200u);
  int inversions = 0;
  for (std::size_t i = 1; i < order.size(); ++i) inversions += order[i] < order[i - 1];
  EXPECT_GT(inversions, 20);
}

TEST(FaultyChannel, AFullQueueLosesInsteadOfGrowing) {
  LinkFaults f;
  f.delay_s = 1e6;
  FaultyChannel<int> channel(f, 1);
  for (int i = 0; i < 5000; ++i) channel.push(i, 0.0);
  EXPECT_EQ(channel.lost(), 5000u - FaultyChannel<int>::kMaxPending);
}

net::Key test_key() {
  net::Key k;
  k.bytes.fill(0x33);
  return k;
}

// Waits (bounded, real time) until the reader's socket has taken `n` datagrams.
template <typename Reader>
bool received(Reader& r, std::uint64_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (r.stats().received < n && std::chrono::steady_clock::now() < deadline) {
    r.poll();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return r.stats().received >= n;
}

TEST(NetFaults, ObserverFeedLosesAboutItsRateUnderTheSocket) {
  double now_s = 10.0;
  const net::Clock clock = [&] { return now_s; };
  net::NetObserverFeed feed(net::loopback(), test_key(), clock);
  LinkFaults f;
  f.loss = 0.3;
  feed.set_faults(f, 42);
  net::ObserverPublisher pub({feed.local_endpoint()}, test_key(), clock);
  for (std::uint32_t i = 1; i <= 1000; ++i) {
    ObserverPoints p;
    p.seq = i;
    p.stamp_s = now_s;
    pub.publish(p);
    ASSERT_TRUE(received(feed, i));
    now_s += 0.1;
  }
  const net::LinkStats& s = feed.stats();
  EXPECT_EQ(s.received, 1000u);
  EXPECT_EQ(s.accepted + s.lost, 1000u);
  EXPECT_NEAR(static_cast<double>(s.lost), 300.0, 70.0);
  EXPECT_EQ(s.dropped(), s.lost);
}

// A flag is state repeated every heartbeat: at 50 % loss both ways a change still gets through
// within a few heartbeats, and the peer keeps hearing it.
TEST(NetFaults, PeerFlagsGetThroughHalfTheDatagramsLost) {
  double now_s = 0.0;
  const net::Clock clock = [&] { return now_s; };
  net::NetPeerLink a(net::loopback(), {}, test_key(), 1, clock, 0.1);
  net::NetPeerLink b(net::loopback(), {}, test_key(), 2, clock, 0.1);
  a.add_peer(b.local_endpoint());
  b.add_peer(a.local_endpoint());
  LinkFaults f;
  f.loss = 0.5;
  a.set_faults(f, 1);
  b.set_faults(f, 2);
  Status heard = Status::kInactive;
  double heard_at = -1.0;
  for (int tick = 0; tick < 40; ++tick, now_s += 0.05) {
    a.publish(Status::kWaiting, 0);  // every control tick, as the controller does
    ASSERT_TRUE(received(b, a.sent()));
    const auto peers = b.peers();
    if (!peers.empty() && peers[0].status == Status::kWaiting && heard_at < 0) {
      heard = peers[0].status;
      heard_at = now_s;
    }
  }
  EXPECT_EQ(heard, Status::kWaiting);
  EXPECT_LE(heard_at, 1.0);
  EXPECT_GT(b.stats().lost, 0u);
  EXPECT_EQ(a.sent(), b.stats().received);  // one peer: one datagram per send
}

}  // namespace
}  // namespace coop
