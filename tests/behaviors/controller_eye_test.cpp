// The eye is read when a state looks: SEARCH and APPROACH read one frame a tick; a robot docked
// and pushing reads none (its eye is against the box), and the blob a state reads is always the
// latest frame's, whatever frames went by unread.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace coop {
namespace {

using test::Rig;

TEST(ControllerEye, ApproachReadsOneFrameEachTick) {
  Rig rig;
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  rig.start(BehaviorState::kApproach);
  for (int k = 0; k < 20; ++k) rig.tick();
  EXPECT_EQ(rig.controller->state(), BehaviorState::kApproach);
  EXPECT_EQ(rig.robot.camera_reads(), 20);
  EXPECT_TRUE(rig.controller->last_blob().seen);
}

TEST(ControllerEye, DockedAndPushingReadsNoFrame) {
  Rig rig;
  test::set_docked(rig.robot);
  rig.start(BehaviorState::kReadyToPush);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kCooperativePush, 0.5));
  rig.run_for(2.0);
  EXPECT_EQ(rig.controller->state(), BehaviorState::kCooperativePush);
  EXPECT_EQ(rig.robot.camera_reads(), 0);
}

TEST(ControllerEye, ALateReadSeesTheLatestFrame) {
  Rig rig;
  test::set_docked(rig.robot);
  rig.start(BehaviorState::kReadyToPush);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kCooperativePush, 0.5));
  // Frames go by unread while pushing: red on the left, then red on the right.
  rig.robot.set_frame(test::red_patch_frame(0, 30));
  rig.tick();
  rig.robot.set_frame(test::red_patch_frame(150, 190));
  rig.tick();
  rig.robot.set_front_ir(0, 0, 0);  // the box moved off
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 30.0));
  const int reads_before_looking = rig.robot.camera_reads();
  // BACKOFF looks once it has backed off, sees red, and approaches: on the latest frame.
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kApproach, 10.0));
  EXPECT_EQ(reads_before_looking, 0);
  EXPECT_GT(rig.robot.camera_reads(), 0);
  EXPECT_TRUE(rig.controller->last_blob().seen);
  EXPECT_GT(rig.controller->last_blob().column, 0.5);
}

}  // namespace
}  // namespace coop
