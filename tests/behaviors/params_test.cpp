// The parameter table: every key round-trips, unknown and out-of-range values are refused.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "coop/behaviors/params.hpp"

namespace coop {
namespace {

double get(const BehaviorParams& p, const BehaviorParamInfo& info) {
  return info.is_integer ? p.*(info.int_field) : p.*(info.real_field);
}

TEST(BehaviorParamsTable, EveryKeyRoundTrips) {
  std::size_t count = 0;
  const BehaviorParamInfo* table = behavior_param_table(&count);
  ASSERT_GT(count, 30u);
  std::set<std::string> keys;
  for (std::size_t i = 0; i < count; ++i) {
    const BehaviorParamInfo& info = table[i];
    EXPECT_TRUE(keys.insert(info.key).second) << "duplicate key " << info.key;
    EXPECT_EQ(find_behavior_param(info.key), &info);
    const BehaviorParams defaults;
    const double d = get(defaults, info);
    EXPECT_GE(d, info.min_value) << info.key << " default out of range";
    EXPECT_LE(d, info.max_value) << info.key << " default out of range";
    for (double v : {info.min_value, info.max_value}) {
      BehaviorParams p;
      EXPECT_EQ(set_behavior_param(p, info.key, v), "") << info.key;
      EXPECT_EQ(get(p, info), v) << info.key;
    }
  }
  EXPECT_EQ(check_behavior_params(BehaviorParams{}), "");
}

TEST(BehaviorParamsTable, FormerlyHardCodedTunablesKeepTheirValues) {
  // The constants the states used before they became parameters: same defaults, same runs.
  const BehaviorParams p;
  EXPECT_EQ(p.creep_steer_ir_span, 1000.0);
  EXPECT_EQ(p.creep_steer_max, 0.5);
  EXPECT_EQ(p.square_pulse_ir_span, 500.0);
  EXPECT_EQ(p.square_pulse_min_fraction, 0.3);
  EXPECT_EQ(p.go_around_lost_ratio, 2.5);
  EXPECT_EQ(p.go_around_speed_fraction, 0.5);
  EXPECT_EQ(p.go_around_steer_max, 0.8);
  EXPECT_EQ(p.go_around_arc_fraction, 0.25);
  // Wheel speeds go up to the Khepera IV's closed-loop limit, 1200 units of 0.678181 mm/s.
  EXPECT_NEAR(find_behavior_param("cruise_speed_mps")->max_value, 1200 * 0.678181e-3, 1e-12);
}

TEST(BehaviorParamsTable, RejectsUnknownAndOutOfRange) {
  BehaviorParams p;
  EXPECT_NE(set_behavior_param(p, "no_such_key", 1.0).find("unknown"), std::string::npos);
  EXPECT_NE(set_behavior_param(p, "d1d2_threshold_px", -5.0).find("out of range"),
            std::string::npos);
  EXPECT_NE(set_behavior_param(p, "jerk_pulses", 2.5).find("whole"), std::string::npos);
  EXPECT_NE(set_behavior_param(p, "backoff_stuck_count", 0.0), "");
  EXPECT_DOUBLE_EQ(p.d1d2_threshold_px, BehaviorParams{}.d1d2_threshold_px);
  EXPECT_EQ(set_behavior_param(p, "d1d2_threshold_px", 40.0), "");
  EXPECT_DOUBLE_EQ(p.d1d2_threshold_px, 40.0);
  p.push_min_s = 8.0;
  p.push_max_s = 5.0;
  EXPECT_NE(check_behavior_params(p), "");
}

}  // namespace
}  // namespace coop
