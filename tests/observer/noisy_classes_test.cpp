// The bound that lets the simulator skip converting most pixels: a colour NoisyClasses calls
// safe must not reach any colour class under any draw of the noise. Checked exhaustively over
// each colour's box of noisy colours, through OpenCV's own conversion (Detector::classify_bgr).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/observer/detector.hpp"

namespace coop::observer {
namespace {

ObserverConfig lab_config() {
  ObserverConfig c;
  c.robot_colours = {{0, HsvRange{105, 135, 120, 255, 70, 255}},
                     {1, HsvRange{145, 165, 120, 255, 70, 255}}};
  return c;
}

// Every colour within [c - down, c + up] per channel (clamped to 0..255), BGR, one row.
cv::Mat noisy_box(const cv::Vec3b& c, int up, int down) {
  std::vector<cv::Vec3b> out;
  for (int b = std::max(0, c[0] - down); b <= std::min(255, c[0] + up); ++b)
    for (int g = std::max(0, c[1] - down); g <= std::min(255, c[1] + up); ++g)
      for (int r = std::max(0, c[2] - down); r <= std::min(255, c[2] + up); ++r)
        out.emplace_back(b, g, r);
  return cv::Mat(out, true).reshape(3, 1);
}

bool any_class(const Detector& d, const cv::Mat& bgr) {
  std::vector<cv::Mat> bits;
  d.classify_bgr(bgr, bits);
  for (const cv::Mat& b : bits)
    if (cv::countNonZero(b) > 0) return true;
  return false;
}

void check_sound(const ObserverConfig& config, int up, int down, int colours, int min_safe) {
  const Detector d(config);
  const NoisyClasses bound(d, up, down);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  int safe = 0, unsafe = 0;
  for (int i = 0; i < colours; ++i) {
    const cv::Vec3b c(byte(rng), byte(rng), byte(rng));
    const bool may = bound.may_be_classified(&c[0]);
    const bool reached = any_class(d, noisy_box(c, up, down));
    if (reached) {
      EXPECT_TRUE(may) << "colour BGR " << c << " reaches a class but was called safe";
    }
    (may ? unsafe : safe) += 1;
  }
  // The bound is of use: some random colours are called safe.
  EXPECT_GT(safe, min_safe);
  EXPECT_GT(unsafe, 0);
}

TEST(NoisyClasses, NoColourCalledSafeReachesAClass) {
  check_sound(lab_config(), 10, 10, 3000, 600);
  check_sound(lab_config(), 3, 6, 3000, 600);
}

TEST(NoisyClasses, SoundForWideAndWrappingRanges) {
  ObserverConfig c = lab_config();
  c.red = HsvRange{160, 25, 60, 255, 40, 255};
  c.green = HsvRange{30, 95, 0, 255, 0, 255};  // takes greys too: diff 0 is possible
  check_sound(c, 5, 5, 3000, 50);              // wide ranges: few colours are safe
}

// Colours just around the thresholds (the floor, the box, the walls of the lab files), where a
// loose bound would err.
TEST(NoisyClasses, SoundNearTheThresholds) {
  const Detector d(lab_config());
  const NoisyClasses bound(d, 10, 10);
  for (const cv::Vec3b& c :
       {cv::Vec3b(125, 140, 150), cv::Vec3b(96, 140, 176), cv::Vec3b(70, 90, 100),
        cv::Vec3b(50, 180, 210), cv::Vec3b(25, 20, 200), cv::Vec3b(60, 220, 40)}) {
    for (int db = -12; db <= 12; db += 3) {
      const cv::Vec3b p(cv::saturate_cast<std::uint8_t>(c[0] + db), c[1],
                        cv::saturate_cast<std::uint8_t>(c[2] - db));
      if (any_class(d, noisy_box(p, 10, 10))) {
        EXPECT_TRUE(bound.may_be_classified(&p[0])) << p;
      }
    }
  }
  const cv::Vec3b floor(125, 140, 150);
  EXPECT_FALSE(bound.may_be_classified(&floor[0]));  // the lab floor: never a class
}

// Every colour plus each draw, saturating, as the noise adds it.
cv::Mat with_draws(const cv::Vec3b& c, const std::vector<cv::Vec3s>& draws) {
  std::vector<cv::Vec3b> out;
  for (const cv::Vec3s& t : draws)
    out.emplace_back(cv::saturate_cast<std::uint8_t>(c[0] + t[0]),
                     cv::saturate_cast<std::uint8_t>(c[1] + t[1]),
                     cv::saturate_cast<std::uint8_t>(c[2] + t[2]));
  return cv::Mat(out, true).reshape(3, 1);
}

// Given the draws that occur, the answer is exact both ways: true exactly when some draw puts
// the colour in a class. Asked twice (the second answer comes from the cache).
TEST(NoisyClasses, ExactForTheDrawsThatOccur) {
  const Detector d(lab_config());
  const int up = 9, down = 8;
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 3.0);
  std::vector<cv::Vec3s> draws{{0, 0, 0}, {9, -8, 9}, {-8, 9, -8}};
  for (int i = 0; i < 600; ++i) {
    cv::Vec3s t;
    for (int k = 0; k < 3; ++k)
      t[k] = static_cast<short>(std::clamp(static_cast<int>(std::lround(normal(rng))), -down, up));
    draws.push_back(t);
  }
  NoisyClasses exact(d, up, down);
  exact.use_draws(draws);
  const NoisyClasses bound(d, up, down);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<cv::Vec3b> colours{{96, 140, 176}, {25, 20, 200}, {60, 220, 40}, {125, 140, 150}};
  for (int i = 0; i < 3000; ++i) colours.emplace_back(byte(rng), byte(rng), byte(rng));
  int dropped = 0, kept = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (const cv::Vec3b& c : colours) {
      const bool reached = any_class(d, with_draws(c, draws));
      ASSERT_EQ(exact.may_be_classified(&c[0]), reached) << "colour BGR " << c;
      if (pass == 0 && bound.may_be_classified(&c[0])) (reached ? kept : dropped) += 1;
    }
  }
  EXPECT_GT(dropped, 10);  // colours the bound lets through that no draw carries into a class
  EXPECT_GT(kept, 10);
}

}  // namespace
}  // namespace coop::observer
