// The time-lapse picture and the video writer.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "coop/sim/geometry.hpp"
#include "coop/sim/render/time_lapse.hpp"
#include "render_fixture.hpp"
#include "temp_dir.hpp"

namespace coop::sim::render::test {
namespace {

// A trial in which the box slides across the Observer's view (no frame overlaps another),
// pushed by the two robots behind it.
std::vector<WorldSnapshot> sliding_box(const Scenario& sc, int n) {
  std::vector<WorldSnapshot> out;
  for (int k = 0; k < n; ++k) {
    WorldSnapshot s = snapshot_of(sc);
    const double t = static_cast<double>(k) / (n - 1);
    s.box.pose = Pose2{0.8 + 2.1 * t, 2.4 - 1.35 * t, deg(57)};
    for (int i = 0; i < 2; ++i) {
      const Vec2 p = to_world(s.box.pose, i == 0 ? -0.2 : 0.2, 0.14);
      s.robots[i].pose = Pose2{p.x, p.y, s.box.pose.theta - deg(90)};
    }
    out.push_back(s);
  }
  return out;
}

// The scene without the box and the robots: a time-lapse background.
cv::Mat background_of(SceneRenderer& r, const WorldSnapshot& s) {
  OverheadOptions empty;
  empty.draw_box = false;
  empty.draw_robots = false;
  return r.render_overhead(s, empty);
}

TEST(TimeLapse, EveryIntervalLeavesItsBoxInThePicture) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  const auto trial = sliding_box(sc, 5);
  const test_support::TempDir dir;
  for (bool with_background : {true, false}) {
    SCOPED_TRACE(with_background ? "background" : "median");
    TimeLapse lapse;
    if (with_background) lapse.set_background(background_of(r, trial[0]));
    for (const auto& s : trial) lapse.add(r.render_overhead(s));
    const cv::Mat picture = lapse.compose();
    // To look at the pictures: COOP_KEEP_TEST_FILES=1 keeps the folder (its path is printed).
    if (std::getenv("COOP_KEEP_TEST_FILES") != nullptr) {
      const auto path = dir / (with_background ? "lapse_bg.png" : "lapse_median.png");
      cv::imwrite(path.string(), picture);
      std::printf("kept %s\n", path.string().c_str());
    }
    // Every frame's markers are in the picture, ghosts reddish, the last one fully red.
    const cv::Mat reddish = hsv_mask(picture, 170, 10, 40, 60);
    const cv::Mat full_red = hsv_mask(picture, 170, 10, 215, 120);  // a ghost is paler
    for (std::size_t k = 0; k < trial.size(); ++k) {
      SCOPED_TRACE("frame " + std::to_string(k));
      for (const Vec3& m : marker_centres(sc.box, trial[k].box.pose)) {
        const cv::Point2d p = r.overhead_model().project(m);
        const cv::Point px(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
        EXPECT_GT(reddish.at<std::uint8_t>(px), 0);
        EXPECT_EQ(full_red.at<std::uint8_t>(px) > 0, k + 1 == trial.size());
      }
    }
    // The final frame is drawn fully opaque: its box region equals the frame.
    const cv::Mat last = r.render_overhead(trial.back());
    const cv::Point2d m =
        r.overhead_model().project(Vec3{trial.back().box.pose.x, trial.back().box.pose.y, 0.183});
    const cv::Rect patch(static_cast<int>(m.x) - 3, static_cast<int>(m.y) - 3, 7, 7);
    EXPECT_LT(cv::norm(picture(patch), last(patch), cv::NORM_INF), 12.0);
  }
}

TEST(TimeLapse, WithABackgroundKeepsOnlyTheMovingObjects) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  const auto trial = sliding_box(sc, 5);
  const cv::Mat background = background_of(r, trial[0]);
  const std::size_t frame_bytes = background.total() * background.elemSize();
  TimeLapse cropped, whole;
  cropped.set_background(background);
  for (const auto& s : trial) {
    const cv::Mat frame = r.render_overhead(s);
    cropped.add(frame);
    whole.add(frame);
  }
  EXPECT_EQ(whole.kept_bytes(), trial.size() * frame_bytes);
  EXPECT_GT(cropped.kept_bytes(), 0u);
  EXPECT_LT(cropped.kept_bytes(), trial.size() * frame_bytes / 20);
  // A frame in which nothing moved adds nothing and changes nothing.
  TimeLapse still;
  still.set_background(background);
  still.add(background);
  EXPECT_EQ(still.kept_bytes(), 0u);
  EXPECT_EQ(cv::norm(still.compose(), background, cv::NORM_INF), 0.0);
  EXPECT_THROW(still.set_background(background), std::logic_error);
}

TEST(TimeLapse, StampsEachExposureWithItsTimeAndDrawsAKey) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  const auto trial = sliding_box(sc, 5);
  TimeLapseOptions no_stamps;
  no_stamps.stamps = false;
  TimeLapse timed, untimed, unstamped(no_stamps);
  const cv::Mat background = background_of(r, trial[0]);
  for (TimeLapse* l : {&timed, &untimed, &unstamped}) l->set_background(background);
  for (std::size_t k = 0; k < trial.size(); ++k) {
    const cv::Mat frame = r.render_overhead(trial[k]);
    timed.add(frame, 10.0 * k);
    untimed.add(frame);
    unstamped.add(frame, 10.0 * k);
  }
  const cv::Mat picture = timed.compose(), plain = untimed.compose();
  if (std::getenv("COOP_RENDER_KEEP") != nullptr) cv::imwrite("/tmp/lapse_stamped.png", picture);
  // Without a time, or with stamps off, nothing is written on the picture.
  EXPECT_EQ(cv::norm(unstamped.compose(), plain, cv::NORM_INF), 0.0);
  cv::Mat diff;
  cv::absdiff(picture, plain, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  const cv::Mat written = diff > 60;
  // A label on every exposure (the frames do not overlap: none is left out) ...
  for (std::size_t k = 0; k < trial.size(); ++k) {
    SCOPED_TRACE("exposure " + std::to_string(k));
    const Pose2& box = trial[k].box.pose;
    const cv::Point2d c = r.overhead_model().project(Vec3{box.x, box.y, 0.1});
    const cv::Rect near(static_cast<int>(c.x) - 50, static_cast<int>(c.y) - 30, 100, 60);
    EXPECT_GT(cv::countNonZero(written(near & cv::Rect(0, 0, diff.cols, diff.rows))), 20);
  }
  // ... and the key in the top-left corner.
  EXPECT_GT(cv::countNonZero(written(cv::Rect(0, 0, diff.cols / 4, diff.rows / 12))), 100);
}

TEST(TimeLapse, ThinsFramesAndWritesPng) {
  TimeLapseOptions opt;
  opt.max_frames = 4;
  TimeLapse lapse(opt);
  for (int k = 0; k < 9; ++k) lapse.add(cv::Mat(40, 60, CV_8UC3, cv::Scalar::all(10 * k)));
  EXPECT_LE(lapse.frame_count(), 4);
  EXPECT_GE(lapse.frame_count(), 2);
  const test_support::TempDir dir;
  const auto path = dir / "lapse.png";
  lapse.write_png(path.string());
  const cv::Mat back = cv::imread(path.string());
  EXPECT_EQ(back.size(), cv::Size(60, 40));
  EXPECT_THROW(TimeLapse().compose(), std::logic_error);
  EXPECT_THROW(lapse.write_png("/nonexistent-dir/x.png"), std::runtime_error);
}

TEST(VideoRecorder, WritesAnMjpgAviThatReadsBack) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  const auto trial = sliding_box(sc, 6);
  const test_support::TempDir dir;
  const auto path = dir / "trial.avi";
  {
    VideoRecorder video(path.string(), 10.0, cv::Size(1920, 1080));
    for (const auto& s : trial) video.write(r.render_overhead(s));
    EXPECT_EQ(video.frame_count(), 6);
    EXPECT_THROW(video.write(cv::Mat(10, 10, CV_8UC3)), std::invalid_argument);
  }
  cv::VideoCapture in(path.string());
  ASSERT_TRUE(in.isOpened());
  int frames = 0;
  cv::Mat f;
  while (in.read(f)) {
    EXPECT_EQ(f.size(), cv::Size(1920, 1080));
    ++frames;
  }
  EXPECT_EQ(frames, 6);
  EXPECT_THROW(VideoRecorder("/nonexistent-dir/x.avi", 10.0, cv::Size(64, 48)), std::runtime_error);
}

}  // namespace
}  // namespace coop::sim::render::test
