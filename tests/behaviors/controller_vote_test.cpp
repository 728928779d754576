// The k-of-N push vote (behavior.push_vote_k): three controllers on mock robots whose status
// links are joined by a perfect in-process link, and scripted peers for staleness.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "rig.hpp"

namespace coop {
namespace {

using test::pushing;
using test::Rig;

// Robots 1..n ticked in lockstep; after each tick every robot hears every started robot's last
// flag and vote (a perfect link). A robot not started yet is not heard at all.
struct Team {
  std::vector<std::unique_ptr<Rig>> rigs;

  Team(int n, int k) {
    for (int id = 1; id <= n; ++id) {
      rigs.emplace_back(new Rig(id));
      rigs.back()->params.push_vote_k = k;
      rigs.back()->peers_live = false;  // the team's link stamps the flags
    }
  }
  Rig& robot(int id) { return *rigs.at(static_cast<std::size_t>(id - 1)); }

  // Docked square against the box with Δ = 0: READY TO PUSH goes to COOPERATIVE PUSH.
  void start_ready(int id) {
    test::set_docked(robot(id).robot);
    robot(id).start(BehaviorState::kReadyToPush);
  }
  // Sees no red: SEARCH, INACTIVE.
  void start_searching(int id) { robot(id).start(BehaviorState::kSearch); }

  void tick() {
    for (auto& r : rigs) {
      if (r->controller) {
        r->tick();
      } else {
        r->now_s += r->dt_s;  // keep its clock in step
      }
    }
    for (auto& to : rigs) {
      for (auto& from : rigs) {
        if (to == from || !from->controller) continue;
        to->robot.set_peer(from->robot.id(), from->robot.last_status(), to->now_s,
                           from->robot.last_votes());
      }
    }
  }
  bool run_until(const std::function<bool()>& done, double max_s) {
    for (double t = 0.0; t < max_s; t += rigs[0]->dt_s) {
      tick();
      if (done()) return true;
    }
    return false;
  }
  void run_for(double seconds) {
    run_until([] { return false; }, seconds);
  }
};

TEST(PushVote, ThreeRobotsTwoWaitingWithKTwoPush) {
  Team team(3, 2);
  team.start_ready(1);
  team.start_ready(2);
  team.start_searching(3);
  ASSERT_TRUE(
      team.run_until([&] { return pushing(team.robot(1)) && pushing(team.robot(2)); }, 1.0));
  EXPECT_EQ(team.robot(1).state(), BehaviorState::kCooperativePush);
  EXPECT_EQ(team.robot(3).controller->status(), Status::kInactive);
  // Each published its vote: the two WAITING robots it counts, itself included.
  EXPECT_EQ(team.robot(1).robot.last_votes(), 2);
  EXPECT_EQ(team.robot(2).robot.last_votes(), 2);
  EXPECT_EQ(team.robot(3).robot.last_votes(), 0);
  EXPECT_EQ(team.robot(1).controller->pushes(), 1);
}

TEST(PushVote, TwoWaitingAreShortOfThreeAndTheDefaultWaitsForEveryPeer) {
  for (int k : {3, 0}) {
    Team team(3, k);
    team.start_ready(1);
    team.start_ready(2);
    team.start_searching(3);
    team.run_for(2.0);
    EXPECT_EQ(team.robot(1).state(), BehaviorState::kCooperativePush) << "k " << k;
    EXPECT_FALSE(pushing(team.robot(1))) << "k " << k;
    EXPECT_FALSE(pushing(team.robot(2))) << "k " << k;
    EXPECT_EQ(team.robot(1).controller->pushes(), 0) << "k " << k;
  }
}

TEST(PushVote, ARobotThatLeavesWaitingReleasesItsVote) {
  Team team(3, 3);
  team.start_ready(1);
  team.start_ready(2);
  team.run_for(0.5);
  ASSERT_EQ(team.robot(2).robot.last_votes(), 2);
  // Robot 2 sees the box move (its front IR changes): BACKOFF, INACTIVE, no vote.
  team.robot(2).robot.set_front_ir(500, 600, 500);
  ASSERT_TRUE(
      team.run_until([&] { return team.robot(2).state() == BehaviorState::kBackoff; }, 0.5));
  team.tick();
  EXPECT_EQ(team.robot(2).robot.last_status(), Status::kInactive);
  EXPECT_EQ(team.robot(2).robot.last_votes(), 0);
  EXPECT_EQ(team.robot(1).robot.last_votes(), 1);
  // Robot 3 arrives: 1 and 3 are two votes, not three. Had robot 2's vote stayed, they would push.
  team.start_ready(3);
  team.run_for(1.0);
  EXPECT_EQ(team.robot(3).robot.last_votes(), 2);
  EXPECT_FALSE(pushing(team.robot(1)));
  EXPECT_FALSE(pushing(team.robot(3)));
  EXPECT_EQ(team.robot(1).controller->pushes(), 0);
}

// A scripted peer on robot 1's link: fresh or stale, its flag and its vote.
struct Scripted {
  Rig rig{1};
  Scripted() {
    rig.params.push_vote_k = 2;
    rig.peers_live = false;
    test::set_docked(rig.robot);
    rig.start(BehaviorState::kReadyToPush);
  }
};

TEST(PushVote, AStalePeerIsNotCounted) {
  Scripted s;
  s.rig.robot.set_peer(2, Status::kWaiting, -10.0, 2);  // last heard 10 s ago
  s.rig.run_for(1.0);
  EXPECT_EQ(s.rig.state(), BehaviorState::kCooperativePush);
  EXPECT_FALSE(pushing(s.rig));
  EXPECT_EQ(s.rig.robot.last_votes(), 1);  // ourselves only
  EXPECT_EQ(s.rig.controller->peer_flags_expired(), 1);
  // Heard again: now it counts, and the two push.
  s.rig.robot.set_peer(2, Status::kWaiting, s.rig.now_s, 2);
  s.rig.peers_live = true;
  ASSERT_TRUE(s.rig.run_until([&] { return pushing(s.rig); }, 0.5));
}

TEST(PushVote, AWaitingPeerThatCountedKIsJoined) {
  Scripted s;
  s.rig.params.push_vote_k = 3;
  s.rig.start(BehaviorState::kReadyToPush);
  // Peer 2 counted three (robot 3 is not heard here yet): the vote carried, join its push.
  s.rig.robot.set_peer(2, Status::kWaiting, 0.0, 3);
  s.rig.peers_live = true;
  ASSERT_TRUE(s.rig.run_until([&] { return pushing(s.rig); }, 0.5));
  EXPECT_EQ(s.rig.robot.last_votes(), 2);
}

TEST(PushVote, AnInactivePeerWithAStaleCountIsNotJoined) {
  Scripted s;
  s.rig.robot.set_peer(2, Status::kInactive, 0.0, 2);  // a count without WAITING is no vote
  s.rig.peers_live = true;
  s.rig.run_for(1.0);
  EXPECT_FALSE(pushing(s.rig));
}

}  // namespace
}  // namespace coop
