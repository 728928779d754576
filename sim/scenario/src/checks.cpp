// Checks across fields, after every value has been read and range-checked on its own.
#include <cmath>
#include <sstream>
#include <string>

#include "coop/platform/math.hpp"
#include "coop/sim/camera_model.hpp"
#include "coop/sim/clearance.hpp"
#include "coop/sim/key_ranges.hpp"
#include "decode.hpp"
#include "reader.hpp"

namespace coop::sim::detail {
namespace {

std::string fmt(double v) {
  std::ostringstream out;
  out.precision(4);
  out << v;
  return out.str();
}

struct Checker {
  const Scenario& s;
  const Node& root;

  [[noreturn]] void error(const std::string& key_path, const std::string& message) const {
    fail(locate(root, key_path), key_path, message);
  }

  void inside_arena(const std::string& key_path, double x, double y) const {
    const double w = s.arena.width_m, l = s.arena.length_m;
    if (x < 0.0 || x > w || y < 0.0 || y > l) {
      error(key_path, "(" + fmt(x) + ", " + fmt(y) + ") m lies outside the arena [0, " + fmt(w) +
                          "] × [0, " + fmt(l) + "] m");
    }
  }

  void range_inside(const std::string& key_path, const std::optional<Range>& range,
                    double extent) const {
    if (range && (range->min < 0.0 || range->max > extent)) {
      error(key_path, "range [" + fmt(range->min) + ", " + fmt(range->max) +
                          "] m reaches outside the arena [0, " + fmt(extent) + "] m");
    }
  }

  void placement() const {
    inside_arena("box.pose", s.box.pose.x, s.box.pose.y);
    inside_arena("goal.pose", s.goal.pose.x, s.goal.pose.y);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      inside_arena("robots." + std::to_string(i) + ".pose", s.robots[i].pose.x, s.robots[i].pose.y);
    }
    for (std::size_t i = 0; i < s.floor.patches.size(); ++i) {
      const Rect& a = s.floor.patches[i].area;
      if (a.x_min >= a.x_max || a.y_min >= a.y_max) {
        error("floor.patches." + std::to_string(i) + ".area",
              "needs x_min_m < x_max_m and y_min_m < y_max_m");
      }
    }
    for (std::size_t i = 0; i < s.floor.bumps.size(); ++i) {
      inside_arena("floor.bumps." + std::to_string(i) + ".centre", s.floor.bumps[i].centre.x,
                   s.floor.bumps[i].centre.y);
    }
    const Randomisation& r = s.experiment.randomise;
    range_inside("experiment.randomise.box_x_m", r.box_x, s.arena.width_m);
    range_inside("experiment.randomise.box_y_m", r.box_y, s.arena.length_m);
    range_inside("experiment.randomise.goal_x_m", r.goal_x, s.arena.width_m);
    range_inside("experiment.randomise.goal_y_m", r.goal_y, s.arena.length_m);
    range_inside("experiment.randomise.robot_x_m", r.robot_x, s.arena.width_m);
    range_inside("experiment.randomise.robot_y_m", r.robot_y, s.arena.length_m);
    if (s.box.markers.kind == MarkerKind::kPatch && 2.0 * s.box.markers.inset_m > s.box.length_m) {
      error("box.markers.inset_m", "patches inset beyond the box's middle");
    }
  }

  // Everything runs on physics steps: nothing can be due more often than a step.
  std::string cm(double m) const { return fmt(100.0 * m) + " cm"; }

  // "inside the wall (clearance 5 cm, distance 4.8 cm)"
  void too_close(const std::string& key_path, const std::string& what, double need,
                 double distance) const {
    error(key_path,
          what + " (clearance " + cm(need) + ", distance " + cm(std::max(0.0, distance)) + ")");
  }

  bool given(std::initializer_list<const char*> path) const {
    const Node* n = &root;
    for (const char* key : path) {
      if (!n->is_map() || !(n = n->find(key))) return false;
    }
    return true;
  }

  static const char* wall_words(double d) {
    return d <= 0.0 ? "inside the wall" : "too near the wall";
  }

  // Poses written by hand (not drawn per trial, not docked) are checked here, where the file's
  // line is known; the trial's placement applies the same rules (placement_conflict).
  void hand_placed() const {
    const Randomisation& r = s.experiment.randomise;
    const double clear = r.min_clearance_m;
    // A pose nobody wrote is the struct's (0, 0): a base file's, not a placement.
    const bool box_fixed = given({"box", "pose"}) && !r.box_x && !r.box_y && !r.box_theta;
    const bool goal_fixed = given({"goal", "pose"}) && !r.goal_x && !r.goal_y;
    const bool robots_fixed =
        !r.dock_robots_behind_box && !r.robot_x && !r.robot_y && !r.robot_theta;
    const Quad box = rect_corners(s.box.pose, s.box.length_m, s.box.width_m);
    const Quad goal = rect_corners(s.goal.pose, s.goal.size_x_m, s.goal.size_y_m);
    if (box_fixed) {
      const double d = quad_wall_clearance(box, s.arena);
      if (d < clear) too_close("box.pose", wall_words(d), clear, d);
    }
    if (goal_fixed) {
      const double d = quad_wall_clearance(goal, s.arena);
      if (d < 0.0) too_close("goal.pose", "through the wall", 0.0, d);
    }
    if (box_fixed && goal_fixed) {
      const double d = quad_quad_distance(box, goal);
      if (d < clear) too_close("goal.pose", d <= 0.0 ? "on the box" : "too near the box", clear, d);
    }
    if (!robots_fixed) return;
    const double radius = s.robot_model.body_radius_m;
    const Node* list = root.find("robots");
    const auto robot_given = [&](std::size_t i) {
      return list && list->is_seq() && i < list->children.size() &&
             list->children[i].find("pose") != nullptr;
    };
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      if (!robot_given(i)) continue;
      const std::string key = "robots." + std::to_string(i) + ".pose";
      const Vec2 c{s.robots[i].pose.x, s.robots[i].pose.y};
      double d = circle_wall_clearance(c, radius, s.arena);
      if (d < clear) too_close(key, wall_words(d), clear, d);
      if (goal_fixed && (d = circle_quad_distance(c, radius, goal)) < clear) {
        too_close(key, d <= 0.0 ? "on the goal" : "too near the goal", clear, d);
      }
      // A robot may stand against the box by hand (docked, as A–D start), never inside it.
      if (box_fixed && (d = circle_quad_distance(c, radius, box)) <= 0.0) {
        too_close(key, "inside the box", 0.0, d);
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (!robot_given(j)) continue;
        d = circle_circle_distance(c, radius, Vec2{s.robots[j].pose.x, s.robots[j].pose.y}, radius);
        if (d < clear) {
          too_close(
              key, std::string(d <= 0.0 ? "overlaps" : "too near") + " robots." + std::to_string(j),
              clear, d);
        }
      }
    }
  }

  void timing() const {
    const double physics = s.timing.physics_hz;
    const std::pair<const char*, double> rates[] = {
        {"timing.control_hz", s.timing.control_hz},
        {"observer.rate_hz", s.experiment.observer.rate_hz},
        {"overhead.rate_hz", s.overhead.rate_hz},
        {"eye.rate_hz", s.eye.rate_hz}};
    for (const auto& [key, hz] : rates) {
      if (hz > physics) {
        error(key, "rate " + fmt(hz) + " Hz exceeds the physics rate " + fmt(physics) +
                       " Hz (timing.physics_hz)");
      }
    }
    if (s.experiment.metrics_sample_s < 1.0 / physics) {
      error("experiment.metrics_sample_s", "sample period " + fmt(s.experiment.metrics_sample_s) +
                                               " s is shorter than one physics step (" +
                                               fmt(1.0 / physics) + " s)");
    }
  }

  void image_sizes() const {
    const Intrinsics& in = s.overhead.intrinsics;
    if (static_cast<long>(in.width_px) * in.height_px > kMaxOverheadPixels) {
      error("overhead.intrinsics.width_px",
            std::to_string(in.width_px) + " × " + std::to_string(in.height_px) +
                " px is more than 3840 × 2160 (4K UHD): its frame buffers would take over 200 MB");
    }
    if (static_cast<long>(s.eye.width_px) * s.eye.height_px > kMaxEyePixels) {
      error("eye.width_px", std::to_string(s.eye.width_px) + " × " +
                                std::to_string(s.eye.height_px) +
                                " px is more than 1280 × 960, rendered per robot every eye frame");
    }
  }

  void robots_present() const {
    const Node* list = root.find("robots");
    if (list && list->is_seq() && list->children.empty()) {
      error("robots", "an empty list: every experiment needs at least one robot");
    }
    if (s.robots.size() > kMaxRobots) {
      error("robots", std::to_string(s.robots.size()) + " robots: at most " +
                          std::to_string(kMaxRobots) +
                          " (each polls every peer, and the Observer tells them apart by colour)");
    }
    const int k = s.behavior.push_vote_k;
    if (k > static_cast<int>(s.robots.size())) {
      error("behavior.push_vote_k", std::to_string(k) + " WAITING robots needed to push, but the " +
                                        "scenario has " + std::to_string(s.robots.size()) +
                                        ": COOPERATIVE PUSH would never start");
    }
  }

  void intrinsics() const {
    const Intrinsics& in = s.overhead.intrinsics;
    const std::string p = "overhead.intrinsics.";
    if (in.fx_px <= 0.0) {
      // Without fx_px everything follows from hfov_deg: stray values would be ignored.
      for (const auto& [key, value] : {std::pair{"fy_px", in.fy_px}, std::pair{"cx_px", in.cx_px},
                                       std::pair{"cy_px", in.cy_px}}) {
        if (value != 0.0) {
          error(p + key, std::string(key) + " given without fx_px (give fx_px, fy_px, cx_px and " +
                             "cy_px together, or hfov_deg alone)");
        }
      }
      return;
    }
    if (in.fy_px <= 0.0) error(p + "fy_px", "fx_px is given, so fy_px must be > 0 too");
    if (!(in.cx_px > 0.0 && in.cx_px < in.width_px)) {
      error(p + "cx_px", "fx_px is given, so cx_px must lie inside the image (0, width_px)");
    }
    if (!(in.cy_px > 0.0 && in.cy_px < in.height_px)) {
      error(p + "cy_px", "fx_px is given, so cy_px must lie inside the image (0, height_px)");
    }
    const double hfov_deg = 2.0 * std::atan(0.5 * in.width_px / in.fx_px) * 180.0 / kPi;
    if (!(hfov_deg > 1.0 && hfov_deg < 179.0)) {
      error(p + "fx_px", "gives a horizontal FOV of " + fmt(hfov_deg) + "°, outside (1°, 179°)");
    }
  }

  // Rendering undistorted and remapping needs, for every output pixel, the undistorted radius
  // whose distorted radius it is: r_d(r) = r(1 + k1 r² + k2 r⁴ + k3 r⁶) must increase strictly
  // from the centre out to the radius of the farthest image corner.
  void distortion() const {
    const Intrinsics& in = s.overhead.intrinsics;
    const Distortion& d = in.distortion;
    const PinholeIntrinsics k = resolve_intrinsics(in);
    double corner = 0.0;
    for (double u : {0.0, static_cast<double>(in.width_px)}) {
      for (double v : {0.0, static_cast<double>(in.height_px)}) {
        corner = std::max(corner, std::hypot((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px));
      }
    }
    const double search = std::max(3.0, 10.0 * corner);
    const double r_fold = radial_monotonic_limit(d, search);
    const double s2 = r_fold * r_fold;
    const double reach = r_fold * (1.0 + s2 * (d.k1 + s2 * (d.k2 + s2 * d.k3)));
    if (reach >= corner) return;
    // Blame the coefficient that pulls the slope down most where it stops increasing.
    const double terms[3] = {3.0 * d.k1 * s2, 5.0 * d.k2 * s2 * s2, 7.0 * d.k3 * s2 * s2 * s2};
    const char* names[3] = {"k1", "k2", "k3"};
    int worst = 0;
    for (int i = 1; i < 3; ++i) {
      if (terms[i] < terms[worst]) worst = i;
    }
    error("overhead.intrinsics.distortion." + std::string(names[worst]),
          "the lens distortion folds the image: r(1 + k1 r² + k2 r⁴ + k3 r⁶) stops increasing at "
          "r = " +
              fmt(r_fold) + " (reaching " + fmt(reach) + "), but the image corners need " +
              fmt(corner));
  }

  void overhead_view() const {
    const OverheadCameraConfig& cam = s.overhead;
    const Vec3 &c = cam.position, &t = cam.look_at;
    if (std::hypot(t.x - c.x, t.y - c.y, t.z - c.z) < 1e-6) {
      error("overhead.look_at", "must differ from overhead.position");
    }
    // A 5 × 5 grid over the floor, corners and centre included.
    int in_front = 0, in_image = 0;
    const CameraProjector projector(cam);
    for (int i = 0; i <= 4; ++i) {
      for (int j = 0; j <= 4; ++j) {
        const Vec3 p{s.arena.width_m * i / 4.0, s.arena.length_m * j / 4.0, 0.0};
        const auto pixel = projector.project(p);
        if (!pixel) continue;
        ++in_front;
        if (inside_image(cam.intrinsics, *pixel)) ++in_image;
      }
    }
    const std::string where = "the overhead camera at (" + fmt(c.x) + ", " + fmt(c.y) + ", " +
                              fmt(c.z) + ") m looking at (" + fmt(t.x) + ", " + fmt(t.y) + ", " +
                              fmt(t.z) + ") m";
    if (in_front == 0) error("overhead.look_at", where + " faces away from the whole arena floor");
    if (in_image == 0) {
      error("overhead.look_at", where +
                                    " sees none of the arena floor (no corner, edge point or "
                                    "centre lands in the image)");
    }
  }
};

}  // namespace

void check_scenario(const Scenario& scenario, const Node& root) {
  const Checker check{scenario, root};
  check.placement();
  check.hand_placed();
  check.timing();
  check.image_sizes();
  check.robots_present();
  check.intrinsics();
  check.distortion();
  check.overhead_view();
}

}  // namespace coop::sim::detail
