// The overhead frame's incremental path (redraw only where the box and robots were or are) gives
// the same bytes as a whole redraw, frame after frame, whatever moves or changes in between.
#include <gtest/gtest.h>

#include <string>

#include "coop/platform/math.hpp"
#include "render_fixture.hpp"

namespace coop::sim::render::test {
namespace {

// Differing pixels per channel, the largest difference and where it is.
struct FrameDiff {
  int differing[3] = {0, 0, 0};
  double max_abs = 0.0;
  cv::Point where{-1, -1};
  bool identical() const { return differing[0] == 0 && differing[1] == 0 && differing[2] == 0; }
  std::string describe() const {
    return "differing B/G/R " + std::to_string(differing[0]) + "/" + std::to_string(differing[1]) +
           "/" + std::to_string(differing[2]) + ", max |diff| " + std::to_string(max_abs) +
           " at (" + std::to_string(where.x) + ", " + std::to_string(where.y) + ")";
  }
};

FrameDiff compare(const cv::Mat& a, const cv::Mat& b) {
  FrameDiff d;
  if (a.size() != b.size() || a.type() != b.type()) {
    d.max_abs = -1.0;
    d.differing[0] = -1;
    return d;
  }
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  for (int c = 0; c < 3; ++c) {
    d.differing[c] = cv::countNonZero(channels[static_cast<std::size_t>(c)]);
    double mx = 0.0;
    cv::Point at;
    cv::minMaxLoc(channels[static_cast<std::size_t>(c)], nullptr, &mx, nullptr, &at);
    if (mx > d.max_abs) {
      d.max_abs = mx;
      d.where = at;
    }
  }
  return d;
}

// One step of the sequence: the snapshot, the options, and what changes before it is drawn.
struct Step {
  WorldSnapshot snap;
  OverheadOptions options;
  bool add_board = false;
  bool clear_extras = false;
  bool render_rgba_first = false;  // render_overhead_rgba before the frame (resets the kept state)
};

double lerp(double a, double b, double t) {
  return a + (b - a) * t;
}

// The box crosses the arena turning; robot 0 circles it; robot 1 drives off the image, behind
// the camera (near-plane fallback) and back; an LED changes colour; one frame without robots,
// one without lens; a checkerboard comes and goes; some frames repeat the previous snapshot.
std::vector<Step> sequence(const Scenario& sc, bool noise) {
  std::vector<Step> out;
  const int n = 26;
  const double w = sc.arena.width_m, l = sc.arena.length_m;
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / (n - 1);
    Step s;
    s.snap = snapshot_of(sc);
    s.snap.time_s = 0.5 * k;
    s.snap.box.pose =
        Pose2{lerp(0.2 * w, 0.8 * w, t), lerp(0.2 * l, 0.8 * l, t), lerp(0.0, 1.3, t)};
    const double a = 6.0 * t;
    s.snap.robots[0].pose = Pose2{s.snap.box.pose.x + 0.55 * std::cos(a),
                                  s.snap.box.pose.y + 0.55 * std::sin(a), a + 0.5 * coop::kPi};
    Pose2& r1 = s.snap.robots[1].pose;
    r1 = Pose2{lerp(0.8 * w, 0.3 * w, t), 0.25 * l, deg(40.0 * k)};
    if (k == 7) r1 = Pose2{w + 6.0, 0.5 * l, 0.0};             // far off to the side
    if (k == 8) r1 = Pose2{-8.0, 0.5 * l, 0.0};                // off the other way
    if (k == 9) r1 = Pose2{-3.0 - 0.5 * w, -4.0 - l, 0.0};     // behind the camera
    if (k == 10) r1 = Pose2{0.05 * w, 0.05 * l, 0.0};          // back in a corner
    if (k >= 5) s.snap.robots[0].top_led = Rgb8{255, 40, 40};  // LED colour change
    if (k >= 17) s.snap.robots[1].top_led = Rgb8{40, 255, 40};
    if (k == 12 || k == 13) s.snap = out.back().snap;  // nothing moved
    s.options.noise = noise;
    s.options.draw_robots = k != 14;
    s.options.lens = k != 20;
    s.add_board = k == 16;
    s.clear_extras = k == 23;
    s.render_rgba_first = k == 21;
    out.push_back(s);
  }
  return out;
}

// Renders the sequence twice, incrementally and whole, on two renderers with the same noise seed
// (sharing the context, as the trial's cameras do), with robot eyes drawn in between.
void expect_identical_sequence(const Scenario& sc, bool noise) {
  SceneRenderer fast(context(), sc, 11), whole(context(), sc, 11);
  Checkerboard board;
  board.pose = Pose2{0.5 * sc.arena.width_m, 0.5 * sc.arena.length_m, deg(15)};
  cv::Mat a, b;
  ImageRgb eye;
  const std::vector<Step> steps = sequence(sc, noise);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Step& s = steps[k];
    for (SceneRenderer* r : {&fast, &whole}) {
      if (s.add_board) r->add_checkerboard(board);
      if (s.clear_extras) r->clear_extras();
    }
    if (s.render_rgba_first) fast.render_overhead_rgba(s.snap);
    fast.render_eye(s.snap, 0, eye);
    fast.render_overhead(s.snap, a, s.options);
    fast.render_eye(s.snap, 1, eye);
    OverheadOptions full = s.options;
    full.incremental = false;
    whole.render_overhead(s.snap, b, full);
    const FrameDiff d = compare(a, b);
    EXPECT_TRUE(d.identical()) << "frame " << k << (noise ? " (noise)" : "") << ": "
                               << d.describe();
  }
  // The fast path was taken: most frames were not redrawn whole, and they drew far less.
  const OverheadRedraw& f = fast.overhead_redraw();
  EXPECT_EQ(f.frames, static_cast<long>(steps.size()));
  EXPECT_LE(f.whole_frames, 10);
  EXPECT_LT(f.pinhole_px, 0.6 * whole.overhead_redraw().pinhole_px);
  EXPECT_EQ(whole.overhead_redraw().whole_frames, static_cast<long>(steps.size()));
}

TEST(IncrementalOverhead, SameBytesAsWholeFramesLabLens) {
  const Scenario sc = arena1();  // the lab lens, noise SD 2
  expect_identical_sequence(sc, true);
  expect_identical_sequence(sc, false);
}

TEST(IncrementalOverhead, SameBytesAsWholeFramesPinholeCamera) {
  Scenario sc = arena1();
  sc.overhead.intrinsics.distortion = Distortion{};
  sc.overhead.intrinsics.width_px = 1279;  // rows of 3837 bytes: not a whole number of vectors
  sc.overhead.intrinsics.height_px = 719;
  expect_identical_sequence(sc, true);
}

TEST(IncrementalOverhead, SameBytesAsWholeFramesWithBlurArena2) {
  Scenario sc = arena2();
  sc.overhead.blur_sigma_px = 0.8;
  expect_identical_sequence(sc, true);
}

// A renderer that only ever draws incrementally gives the frames of a fresh renderer per frame.
TEST(IncrementalOverhead, KeptFrameMatchesAFreshRenderer) {
  const Scenario sc = arena1();
  SceneRenderer kept(context(), sc, 3);
  OverheadOptions quiet;
  quiet.noise = false;
  WorldSnapshot s = snapshot_of(sc);
  for (int k = 0; k < 4; ++k) {
    s.box.pose.x += 0.05;
    s.robots[0].pose.y += 0.04;
    const cv::Mat a = kept.render_overhead(s, quiet);
    SceneRenderer fresh(context(), sc, 3);
    const FrameDiff d = compare(a, fresh.render_overhead(s, quiet));
    EXPECT_TRUE(d.identical()) << "frame " << k << ": " << d.describe();
  }
  EXPECT_EQ(kept.overhead_redraw().whole_frames, 1);
}

}  // namespace
}  // namespace coop::sim::render::test
