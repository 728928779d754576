// coop-world-demo: two robots docked behind the box push straight ahead for a while; prints the
// box's displacement and rotation and the world's state hash. Headless, faster than real time.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "coop/platform/math.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop/sim/world.hpp"
#include "coop_args.hpp"
#include "coop_tool.hpp"

namespace {

using namespace coop::sim;
using coop::kPi;

constexpr double kDockGap_m = 0.003;

struct Options {
  std::string path;  ///< empty: the Scenario defaults
  std::vector<Override> overrides;
  double seconds = 30.0;
  std::uint64_t seed = 1;
  double speed_mps = 0.1;
};

const char* kUsage =
    "usage: coop-world-demo [scenario.yaml] [--set key=value ...] [--seconds 30] [--seed N]\n"
    "                       [--speed 0.1]\n"
    "Two robots docked behind the box push straight at --speed m/s for --seconds simulated\n"
    "seconds; prints the box displacement (m), rotation (deg) and the world state hash.\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "coop-world-demo: " << message << "\n" << kUsage;
  std::exit(2);
}

Options parse_words(coop::tool::Args& words) {
  Options o;
  while (!words.done()) {
    const std::string a = words.next();
    coop::tool::exit_if_help_or_version(a, "coop-world-demo", kUsage);
    if (a == "--set") {
      o.overrides.push_back(parse_override(words.value(a)));
    } else if (a == "--seconds") {
      o.seconds = coop::tool::parse_number(a, words.value(a));
      if (o.seconds < 0 || o.seconds > 1e6) usage_error("--seconds must be in 0..1e6");
    } else if (a == "--seed") {
      o.seed = coop::tool::parse_u64(a, words.value(a));
    } else if (a == "--speed") {
      o.speed_mps = coop::tool::parse_number(a, words.value(a));
    } else if (!a.empty() && a[0] == '-') {
      usage_error("unknown option " + a);
    } else if (o.path.empty()) {
      o.path = a;
    } else {
      usage_error("more than one scenario file");
    }
  }
  return o;
}

Options parse_args(int argc, char** argv) {
  return coop::tool::parse_or_fail(argc, argv, parse_words, usage_error);
}

/// Without a scenario file the defaults leave box and goal at the origin: centre the box and
/// put the goal ahead of it (unless --set placed them).
void place_defaults(Scenario& s) {
  if (s.box.pose.x == 0.0 && s.box.pose.y == 0.0) {
    s.box.pose = Pose2{s.arena.width_m / 2, s.arena.length_m / 2 - 0.6, 0.0};
  }
  if (s.goal.pose.x == 0.0 && s.goal.pose.y == 0.0) {
    s.goal.pose = Pose2{s.box.pose.x, s.box.pose.y + 1.2, 0.0};
  }
}

/// Two robots against the box's long face away from the goal, one a quarter length from the
/// centre towards each end, facing the box.
void dock_two_robots(Scenario& s) {
  const Pose2 b = s.box.pose;
  const double nx = -std::sin(b.theta), ny = std::cos(b.theta);  // the box's +y face normal
  const double side = nx * (s.goal.pose.x - b.x) + ny * (s.goal.pose.y - b.y) >= 0 ? 1.0 : -1.0;
  const double back = s.box.width_m / 2 + s.robot_model.body_radius_m + kDockGap_m;
  const double heading = std::atan2(side * ny, side * nx);
  s.robots.resize(2);
  for (int i = 0; i < 2; ++i) {
    const double along = (i == 0 ? 1.0 : -1.0) * s.box.length_m / 4;
    s.robots[i].id = i;
    s.robots[i].pose = Pose2{b.x + along * std::cos(b.theta) - side * back * nx,
                             b.y + along * std::sin(b.theta) - side * back * ny, heading};
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_args(argc, argv);
    Scenario s;
    if (o.path.empty()) {
      s = load_scenario_text("{}", "<defaults>", o.overrides);
      place_defaults(s);
    } else {
      s = load_scenario(o.path, o.overrides);
    }
    dock_two_robots(s);
    World world(s, o.seed);
    for (int i = 0; i < world.robot_count(); ++i)
      world.set_wheel_speeds(i, o.speed_mps, o.speed_mps);
    const long steps = std::lround(o.seconds / world.step_s());
    for (long i = 0; i < steps; ++i) world.step();

    const WorldSnapshot snap = world.snapshot();
    const double moved = std::hypot(snap.box.pose.x - s.box.pose.x, snap.box.pose.y - s.box.pose.y);
    const double turned = std::remainder(snap.box.pose.theta - s.box.pose.theta, 2 * kPi);
    std::printf("scenario: %s\n", o.path.empty() ? "<defaults>" : o.path.c_str());
    std::printf("simulated: %.2f s, seed %llu, push speed %.3f m/s\n", snap.time_s,
                static_cast<unsigned long long>(o.seed), o.speed_mps);
    std::printf("box displacement: %.4f m\n", moved);
    std::printf("box rotation: %.3f deg\n", turned * 180.0 / kPi);
    std::printf("box touches goal: %s\n", snap.box_touches_goal ? "yes" : "no");
    std::printf("state hash: %016llx\n", static_cast<unsigned long long>(world.state_hash()));
    return 0;
  } catch (const ScenarioError& e) {
    std::cerr << "coop-world-demo: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "coop-world-demo: error: " << e.what() << "\n";
    return 1;
  }
}
