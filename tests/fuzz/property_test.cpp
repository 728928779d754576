// Property: every scenario the loader accepts builds a world, steps one simulated second and
// evaluates the metrics without a crash, a hang or a non-finite pose. 1,000 random valid
// scenarios from a fixed seed; keys are drawn from each group's range table rows (log-uniform
// where a range spans decades), poses inside the arena. Drafts the loader rejects are counted,
// not failures: they show the cross-key checks at work.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <sstream>

#include "coop/platform/link_faults.hpp"
#include "coop/sim/key_ranges.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "exercise.hpp"

namespace coop::sim {
namespace {

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * rng_.uniform(); }
  bool chance(double p) { return rng_.uniform() < p; }
  int whole(int lo, int hi) { return lo + static_cast<int>(rng_.uniform() * (hi - lo + 1)); }
  // A value of the key's row: log-uniform if the range is positive and spans decades.
  double key(const std::string& path) {
    const KeyRange* r = find_key_range(path);
    if (!r) throw std::logic_error(path + ": no range row");
    const double lo = r->lo_open ? r->lo + 1e-9 * (r->hi - r->lo) : r->lo;
    const double hi = r->hi_open ? r->hi - 1e-9 * (r->hi - r->lo) : r->hi;
    double v =
        lo > 0 && hi / lo > 100 ? std::exp(uniform(std::log(lo), std::log(hi))) : uniform(lo, hi);
    return r->whole ? std::round(v) : v;
  }

 private:
  FaultRng rng_;
};

// A draft scenario: each listed key present with probability p, from its row's range.
std::string draft(Draw& d) {
  std::ostringstream y;
  y.precision(17);
  const double p = 0.3;
  const double w = d.chance(0.5) ? d.uniform(1.0, 8.0) : d.key("arena.width_m");
  const double l = d.chance(0.5) ? d.uniform(1.0, 8.0) : d.key("arena.length_m");
  y << "arena: {width_m: " << w << ", length_m: " << l
    << ", walls: " << (d.chance(0.8) ? "true" : "false") << "}\n";
  const auto group = [&](const char* name, std::initializer_list<const char*> keys) {
    std::ostringstream g;
    g.precision(17);
    for (const char* k : keys)
      if (d.chance(p)) g << "  " << k << ": " << d.key(std::string(name) + "." + k) << "\n";
    if (!g.str().empty()) y << name << ":\n" << g.str();
  };
  const int patches = d.chance(0.3) ? d.whole(1, 20) : 0;
  y << "floor:\n  box_mu: " << d.key("floor.box_mu") << "\n  patches:\n";
  for (int i = 0; i < patches; ++i) {
    const double x = d.uniform(-1.0, w), yy = d.uniform(-1.0, l);
    y << "    - {area: {x_min_m: " << x << ", y_min_m: " << yy << ", x_max_m: " << x + 0.5
      << ", y_max_m: " << yy + 0.5 << "}, mu: " << d.key("floor.patches.0.mu") << "}\n";
  }
  group("robot_model", {"body_radius_m", "body_height_m", "mass_kg", "wheel_base_m",
                        "wheel_radius_m", "max_drive_force_n", "accel_limit_mps2",
                        "wheel_speed_noise_frac", "wheel_speed_noise_tau_s", "ir_noise_sd",
                        "ir_ring_radius_m", "ir_height_m", "ir_cone_half_angle_deg"});
  group("timing", {"physics_hz", "control_hz"});
  group("link", {"loss", "duplicate", "reorder", "delay_s"});
  const auto pose = [&](const char* indent) {
    y << indent << "pose: {x_m: " << d.uniform(0.0, w) << ", y_m: " << d.uniform(0.0, l)
      << ", theta_deg: " << d.uniform(-360, 360) << "}\n";
  };
  y << "box:\n";
  for (const char* k : {"length_m", "width_m", "height_m", "mass_kg", "robot_contact_mu"})
    if (d.chance(p)) y << "  " << k << ": " << d.key(std::string("box.") + k) << "\n";
  pose("  ");
  y << "goal:\n";
  for (const char* k : {"size_x_m", "size_y_m", "height_m"})
    if (d.chance(p)) y << "  " << k << ": " << d.key(std::string("goal.") + k) << "\n";
  pose("  ");
  const int robots = d.chance(0.9) ? d.whole(1, 3) : d.whole(1, static_cast<int>(kMaxRobots));
  y << "robots:\n";
  for (int i = 0; i < robots; ++i) {
    y << "  - id: " << i << "\n";
    pose("    ");
  }
  y << "experiment:\n  metrics_sample_s: " << d.key("experiment.metrics_sample_s")
    << "\n  randomise:\n    min_clearance_m: " << d.uniform(0.0, 0.1) << "\n";
  return y.str();
}

TEST(Property, ThousandRandomValidScenariosBuildStepAndEvaluate) {
  Draw d(16);
  int valid = 0, rejected = 0;
  double worst_s = 0.0, total_s = 0.0;
  while (valid < 1000) {
    const std::string yaml = draft(d);
    Scenario sc;
    try {
      sc = load_scenario_text(yaml, "property.yaml");
    } catch (const ScenarioError&) {
      ++rejected;
      ASSERT_LT(rejected, 20000) << "the generator makes almost nothing valid";
      continue;
    }
    ++valid;
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_NO_THROW(testing::exercise_scenario(sc, 1.0)) << yaml;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total_s += s;
    worst_s = std::max(worst_s, s);
  }
  // For the report (not asserted: speed goals belong to benchmarks; ctest's TIMEOUT bounds it).
  std::cout << "property: " << valid << " valid, " << rejected << " rejected drafts; world+step+"
            << "metrics " << total_s << " s in all, worst " << worst_s << " s\n";
  EXPECT_GT(valid, 0);
}

}  // namespace
}  // namespace coop::sim
