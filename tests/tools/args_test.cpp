// coop::tool's strict argument helper: whole words only, and every error names its flag.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "coop_args.hpp"

namespace coop::tool {
namespace {

std::string error_of(void (*f)()) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(ToolArgs, NumbersMustBeTheWholeWord) {
  EXPECT_DOUBLE_EQ(parse_positive("--fps", "10"), 10.0);
  EXPECT_THROW(parse_positive("--fps", "10x"), UsageError);
  EXPECT_THROW(parse_positive("--fps", ""), UsageError);
  EXPECT_THROW(parse_positive("--fps", "0"), UsageError);
  EXPECT_THROW(parse_positive("--fps", "inf"), UsageError);
  EXPECT_THROW(parse_number("--yaw", "nan"), UsageError);
  EXPECT_DOUBLE_EQ(parse_number("--yaw", "-12.5"), -12.5);
  EXPECT_THROW(parse_u64("--seed", "-1"), UsageError);
  EXPECT_THROW(parse_u64("--seed", "+1"), UsageError);
  EXPECT_THROW(parse_u64("--seed", "99999999999999999999"), UsageError);
  EXPECT_EQ(parse_u64("--seed", "18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(parse_integer("--eye", "1", 0, 4), 1);
  EXPECT_THROW(parse_integer("--eye", "5", 0, 4), UsageError);
  EXPECT_THROW(parse_integer("--eye", "1.0", 0, 4), UsageError);
}

TEST(ToolArgs, ErrorsNameTheFlagAndTheWord) {
  const std::string fps = error_of([] { parse_positive("--fps", "10x"); });
  EXPECT_NE(fps.find("--fps"), std::string::npos) << fps;
  EXPECT_NE(fps.find("'10x'"), std::string::npos) << fps;
  const std::string eye = error_of([] { parse_integer("--eye", "x", 0, 4); });
  EXPECT_NE(eye.find("--eye"), std::string::npos) << eye;
  EXPECT_NE(eye.find("0..4"), std::string::npos) << eye;
  EXPECT_EQ(eye.find("stoi"), std::string::npos) << eye;
}

TEST(ToolArgs, WalksWordsAndRefusesAFlagWithoutValue) {
  const char* argv[] = {"tool", "--out", "dir", "--fps"};
  Args words(4, argv);
  EXPECT_EQ(words.next(), "--out");
  EXPECT_EQ(words.value("--out"), "dir");
  EXPECT_EQ(words.next(), "--fps");
  EXPECT_TRUE(words.done());
  try {
    words.value("--fps");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--fps: missing value");
  }
}

TEST(ToolArgs, SplitPairNeedsExactlyTwoHalves) {
  EXPECT_EQ(split_pair("--pattern", "9x6", 'x', "WxH").first, "9");
  EXPECT_EQ(split_pair("--pattern", "9x6", 'x', "WxH").second, "6");
  EXPECT_THROW(split_pair("--pattern", "9x6x2", 'x', "WxH"), UsageError);
  EXPECT_THROW(split_pair("--pattern", "x6", 'x', "WxH"), UsageError);
  EXPECT_THROW(split_pair("--origin", "1.0", ',', "X,Y"), UsageError);
}

TEST(ToolArgs, ParseOrFailHandsTheErrorToTheTool) {
  const char* argv[] = {"tool", "--n", "3x"};
  std::string failed;
  const int n = parse_or_fail(
      3, argv,
      [](Args& words) {
        words.next();
        return static_cast<int>(parse_integer("--n", words.value("--n"), 0, 9));
      },
      [&failed](const std::string& message) { failed = message; });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(failed, "--n: expected an integer in 0..9, got '3x'");
}

}  // namespace
}  // namespace coop::tool
