// The in-process overwrite board: latest wins, sequence numbers, validity, many threads.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "coop/observer/board.hpp"

namespace coop::observer {
namespace {

ObserverPoints points(double x, bool goal_valid, std::uint32_t seq = 0) {
  ObserverPoints p;
  p.marker_a = PixelPoint{x, 2 * x, true};
  p.marker_b = PixelPoint{x + 1, 0, true};
  p.goal = PixelPoint{3 * x, 0, goal_valid};
  p.seq = seq;
  p.stamp_s = x / 10;
  return p;
}

TEST(ObserverBoard, EmptyBeforeTheFirstPublish) {
  ObserverBoard board;
  const ObserverPoints p = board.latest();
  EXPECT_EQ(p.seq, 0u);
  EXPECT_FALSE(p.marker_a.valid);
  EXPECT_FALSE(p.marker_b.valid);
  EXPECT_FALSE(p.goal.valid);
  EXPECT_EQ(board.publications(), 0u);
}

TEST(ObserverBoard, LatestValueWinsAndValidityIsKept) {
  ObserverBoard board;
  board.publish(points(1, true));
  board.publish(points(2, true));
  board.publish(points(3, false));  // goal not seen in the newest frame
  ObserverFeed& feed = board;       // what a robot holds
  const ObserverPoints p = feed.latest();
  EXPECT_EQ(p.marker_a.x_px, 3.0);
  EXPECT_EQ(p.marker_a.y_px, 6.0);
  EXPECT_FALSE(p.goal.valid);  // not the older valid goal
  EXPECT_DOUBLE_EQ(p.stamp_s, 0.3);
  EXPECT_EQ(board.publications(), 3u);
}

TEST(ObserverBoard, SequenceNumbersAreAssignedOrKept) {
  ObserverBoard board;
  board.publish(points(1, true));
  EXPECT_EQ(board.seq(), 1u);
  board.publish(points(2, true));
  EXPECT_EQ(board.latest().seq, 2u);
  board.publish(points(3, true, 40));  // the Observer's own frame number
  EXPECT_EQ(board.latest().seq, 40u);
  board.publish(points(4, true));
  EXPECT_EQ(board.latest().seq, 41u);
}

TEST(ObserverBoard, ConcurrentReadersSeeWholeFramesInOrder) {
  ObserverBoard board;
  constexpr int kFrames = 5000;
  std::atomic<bool> done{false};
  std::atomic<int> torn{0}, backwards{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r) {
    readers.emplace_back([&] {
      std::uint32_t last = 0;
      while (!done.load()) {
        const ObserverPoints p = board.latest();
        if (p.seq == 0) continue;
        // Every field of one publish belongs to the same frame.
        if (p.marker_a.x_px != p.seq || p.marker_a.y_px != 2.0 * p.seq ||
            p.goal.x_px != 3.0 * p.seq)
          ++torn;
        if (p.seq < last) ++backwards;
        last = p.seq;
      }
    });
  }
  for (int i = 1; i <= kFrames; ++i)
    board.publish(points(i, i % 2 == 0, static_cast<std::uint32_t>(i)));
  done = true;
  for (auto& t : readers) t.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(backwards.load(), 0);
  EXPECT_EQ(board.latest().seq, static_cast<std::uint32_t>(kFrames));
}

}  // namespace
}  // namespace coop::observer
