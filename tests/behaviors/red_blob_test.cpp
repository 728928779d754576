// The eye's red-blob helper on synthetic frames whose red patch is known.
#include <gtest/gtest.h>

#include "coop/behaviors/red_blob.hpp"

#include <algorithm>
#include <cstdint>
#include "rig.hpp"

namespace coop {
namespace {

RedBlobConfig config() {
  return RedBlobConfig::from_params(BehaviorParams{});
}

TEST(RedBlob, LeftCentreRight) {
  const RedBlob left = detect_red_blob(test::red_patch_frame(0, 30), config());
  const RedBlob centre = detect_red_blob(test::red_patch_frame(86, 106), config());
  const RedBlob right = detect_red_blob(test::red_patch_frame(170, 192), config());
  EXPECT_EQ(left.side, BlobSide::kLeft);
  EXPECT_EQ(centre.side, BlobSide::kCentre);
  EXPECT_EQ(right.side, BlobSide::kRight);
  // Columns 0–29: centroid at pixel 14.5 + 0.5 of 192 → 2·15/192 − 1.
  EXPECT_NEAR(left.column, 2.0 * 15.0 / 192.0 - 1.0, 1e-9);
  EXPECT_NEAR(centre.column, 0.0, 1e-9);
  EXPECT_GT(right.column, 0.8);
}

TEST(RedBlob, SteersToTheLargestBlobNotBetweenTwo) {
  // Both of the box's markers in view, the nearer (larger) on the right: the centroid of all
  // red would be near the middle, between them, where there is no marker to push.
  ImageRgb f = mock::solid_frame(192, 144, test::grey());
  mock::fill_rect(f, 10, 50, 30, 70, test::red());    // 20 × 20, far marker
  mock::fill_rect(f, 150, 40, 190, 80, test::red());  // 40 × 40, near marker
  const RedBlob blob = detect_red_blob(f, config());
  EXPECT_EQ(blob.red_pixels, 400 + 1600);
  EXPECT_EQ(blob.side, BlobSide::kRight);
  EXPECT_NEAR(blob.column, 2.0 * 170.0 / 192.0 - 1.0, 1e-9);  // columns 150–189: centre 170
  EXPECT_NEAR(blob.row, 2.0 * 60.0 / 144.0 - 1.0, 1e-9);
}

TEST(RedBlob, FractionCountsRedPixels) {
  const RedBlob blob = detect_red_blob(test::red_patch_frame(0, 30), config());
  EXPECT_EQ(blob.red_pixels, 30 * 40);
  EXPECT_NEAR(blob.fraction, 1200.0 / (192.0 * 144.0), 1e-12);
  EXPECT_TRUE(blob.seen);
  EXPECT_FALSE(blob.dark);
}

TEST(RedBlob, GreyFrameHasNoRed) {
  const RedBlob blob = detect_red_blob(mock::solid_frame(192, 144, test::grey()), config());
  EXPECT_FALSE(blob.seen);
  EXPECT_EQ(blob.side, BlobSide::kNone);
  EXPECT_EQ(blob.red_pixels, 0);
}

TEST(RedBlob, TooFewPixelsIsNotSeen) {
  ImageRgb f = mock::solid_frame(192, 144, test::grey());
  mock::fill_rect(f, 10, 10, 12, 12, test::red());  // 4 px < 0.2 % of 27 648
  const RedBlob blob = detect_red_blob(f, config());
  EXPECT_EQ(blob.red_pixels, 4);
  EXPECT_FALSE(blob.seen);
}

TEST(RedBlob, DarkFrameIsBlind) {
  EXPECT_TRUE(detect_red_blob(mock::solid_frame(192, 144, Rgb8{8, 6, 6}), config()).dark);
  EXPECT_TRUE(detect_red_blob(ImageRgb{}, config()).dark);
  ImageRgb truncated = mock::solid_frame(192, 144, test::grey());
  truncated.rgb.resize(100);
  EXPECT_TRUE(detect_red_blob(truncated, config()).dark);
}

TEST(RedBlob, RedTestRejectsOtherHues) {
  const RedBlobConfig c = config();
  EXPECT_TRUE(is_red(200, 30, 25, c));
  EXPECT_TRUE(is_red(200, 60, 30, c));     // hue ≈ 11°
  EXPECT_FALSE(is_red(200, 120, 30, c));   // orange, hue ≈ 32°
  EXPECT_FALSE(is_red(200, 30, 120, c));   // pink-purple, hue ≈ −32°
  EXPECT_FALSE(is_red(200, 160, 150, c));  // pale: saturation 0.25
  EXPECT_FALSE(is_red(50, 5, 5, c));       // too dark
  EXPECT_FALSE(is_red(30, 200, 30, c));    // green
}

// detect_red_blob counts with a table of is_red's answers: every colour (one 256 × 256 frame of
// green × blue per red level) gives is_red's count and the mean value a double sum gives, for
// the default thresholds and for others (the table must follow a change of config).
TEST(RedBlob, CountsEveryColourAsIsRedDoes) {
  RedBlobConfig tight = config();
  tight.hue_tolerance_rad = 0.12;
  tight.min_saturation = 0.7;
  tight.min_value = 0.5;
  for (const RedBlobConfig& c : {config(), tight, config()}) {
    for (int r = 0; r < 256; ++r) {
      ImageRgb f = mock::solid_frame(256, 256, Rgb8{0, 0, 0});
      int expected = 0;
      double sum = 0.0;
      for (int b = 0; b < 256; ++b) {
        for (int g = 0; g < 256; ++g) {
          std::uint8_t* p = &f.rgb[(static_cast<std::size_t>(b) * 256 + g) * 3];
          p[0] = static_cast<std::uint8_t>(r);
          p[1] = static_cast<std::uint8_t>(g);
          p[2] = static_cast<std::uint8_t>(b);
          expected += is_red(p[0], p[1], p[2], c) ? 1 : 0;
          sum += std::max({r, g, b});
        }
      }
      const RedBlob blob = detect_red_blob(f, c);
      ASSERT_EQ(blob.red_pixels, expected) << "red " << r;
      ASSERT_EQ(blob.mean_value, sum / (255.0 * 256 * 256)) << "red " << r;
    }
  }
}

}  // namespace
}  // namespace coop
