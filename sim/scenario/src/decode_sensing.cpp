// The sensing and run groups of a scenario file: overhead, eye, observer, behavior,
// experiment, timing.
#include "decode.hpp"
#include "reader.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "coop/sim/camera_model.hpp"

#include "coop/behaviors/params.hpp"
#include "coop/platform/math.hpp"

namespace coop::sim::detail {
namespace {

const Node& or_empty(const Node* node) {
  static const Node empty;
  return node ? *node : empty;
}

// Returns whether the key was given.
bool read_vec3(MapReader& parent, const std::string& key, Vec3& v) {
  const Node* node = parent.take(key);
  MapReader r(or_empty(node), parent.child_path(key));
  r.number("x_m", v.x);
  r.number("y_m", v.y);
  r.number("z_m", v.z);
  r.finish();
  return node != nullptr;
}

// The struct's default pose (all zeros) sees nothing. Unless the file says otherwise the camera
// looks at the arena's centre, straight down from just high enough to see the whole floor.
void default_camera_pose(const ArenaConfig& arena, bool has_position, bool has_look_at,
                         OverheadCameraConfig& cam) {
  if (!has_look_at) cam.look_at = Vec3{0.5 * arena.width_m, 0.5 * arena.length_m, 0.0};
  if (has_position) return;
  const PinholeIntrinsics k = resolve_intrinsics(cam.intrinsics);
  const double tan_x = 0.5 * cam.intrinsics.width_px / k.fx_px;
  const double tan_y = 0.5 * cam.intrinsics.height_px / k.fy_px;
  double height = 0.0;
  for (double x : {0.0, arena.width_m}) {
    for (double y : {0.0, arena.length_m}) {
      height = std::max(
          {height, std::abs(x - cam.look_at.x) / tan_x, std::abs(y - cam.look_at.y) / tan_y});
    }
  }
  cam.position = Vec3{cam.look_at.x, cam.look_at.y, cam.look_at.z + 1.1 * height + 0.01};
}

void read_intrinsics(MapReader& parent, Intrinsics& in) {
  MapReader r(or_empty(parent.take("intrinsics")), parent.child_path("intrinsics"));
  r.integer("width_px", in.width_px);
  r.integer("height_px", in.height_px);
  r.angle_deg("hfov_deg", in.hfov_rad);
  r.number("fx_px", in.fx_px);
  r.number("fy_px", in.fy_px);
  r.number("cx_px", in.cx_px);
  r.number("cy_px", in.cy_px);
  MapReader d(or_empty(r.take("distortion")), r.child_path("distortion"));
  d.number("k1", in.distortion.k1);
  d.number("k2", in.distortion.k2);
  d.number("p1", in.distortion.p1);
  d.number("p2", in.distortion.p2);
  d.number("k3", in.distortion.k3);
  d.finish();
  r.finish();
}

void read_overhead(MapReader& top, const ArenaConfig& arena, OverheadCameraConfig& cam) {
  MapReader r(or_empty(top.take("overhead")), "overhead");
  const bool has_position = read_vec3(r, "position", cam.position);
  const bool has_look_at = read_vec3(r, "look_at", cam.look_at);
  read_intrinsics(r, cam.intrinsics);
  default_camera_pose(arena, has_position, has_look_at, cam);
  r.number("noise_sd", cam.noise_sd);
  r.number("blur_sigma_px", cam.blur_sigma_px);
  r.number("rate_hz", cam.rate_hz);
  r.finish();
}

void read_mode(MapReader& r, SensingMode& mode) {
  int m = static_cast<int>(mode);
  r.choice("mode", {"pixels", "projected"}, m);
  mode = static_cast<SensingMode>(m);
}

void read_eye(MapReader& top, EyeCameraConfig& eye) {
  MapReader r(or_empty(top.take("eye")), "eye");
  r.integer("width_px", eye.width_px);
  r.integer("height_px", eye.height_px);
  r.angle_deg("hfov_deg", eye.hfov_rad);
  int lens = static_cast<int>(eye.lens);
  r.choice("lens", {"pinhole", "equisolid"}, lens);
  eye.lens = static_cast<EyeLens>(lens);
  r.number("height_m", eye.height_m);
  r.number("near_m", eye.near_m);
  r.number("rate_hz", eye.rate_hz);
  read_mode(r, eye.mode);
  r.finish();
}

void read_hsv(const Node& node, const std::string& path, observer::HsvRange& hsv) {
  MapReader r(node, path);
  r.integer("h_min", hsv.h_min);
  r.integer("h_max", hsv.h_max);
  r.integer("s_min", hsv.s_min);
  r.integer("s_max", hsv.s_max);
  r.integer("v_min", hsv.v_min);
  r.integer("v_max", hsv.v_max);
  r.finish();
  // Hue may wrap (h_min > h_max spans red); saturation and value may not.
  if (hsv.s_min > hsv.s_max) fail(locate(node, "s_min"), path + ".s_min", "s_min exceeds s_max");
  if (hsv.v_min > hsv.v_max) fail(locate(node, "v_min"), path + ".v_min", "v_min exceeds v_max");
}

void read_observer(MapReader& top, observer::ObserverConfig& obs, ObserverRunConfig& run) {
  MapReader r(or_empty(top.take("observer")), "observer");
  if (const Node* n = r.take("red")) read_hsv(*n, "observer.red", obs.red);
  if (const Node* n = r.take("green")) read_hsv(*n, "observer.green", obs.green);
  if (const Node* n = r.take("robot_colours"); n && !n->is_null()) {
    // A map from robot id to its top marker's HSV range.
    if (!n->is_map()) fail(n->where, "observer.robot_colours", "expected a map: robot id → HSV");
    obs.robot_colours.clear();
    for (const Node& entry : n->children) {
      // The key is checked as an id before it becomes part of a path (it may hold any text).
      const std::string path = "observer.robot_colours." + entry.key;
      Node id_node;
      id_node.kind = Node::Kind::kScalar;
      id_node.scalar = entry.key;
      id_node.where = entry.key_where;
      const int id = to_integer(id_node, path, table_bounds("observer.robot_colours.*"));
      observer::HsvRange hsv;
      read_hsv(entry, path, hsv);
      obs.robot_colours.emplace_back(id, hsv);
    }
  }
  r.number("min_blob_area_px", obs.min_blob_area_px);
  r.number("rate_hz", run.rate_hz);
  r.boolean("use_network", run.use_network);
  read_mode(r, run.mode);
  r.number("projected_noise_px", run.projected_noise_px);
  r.number("projected_noise_corr_px", run.projected_noise_corr_px);
  r.number("projected_noise_frame_px", run.projected_noise_frame_px);
  r.finish();
}

void read_behavior(MapReader& top, BehaviorParams& params) {
  const Node* node = top.take("behavior");
  if (!node || node->is_null()) return;
  if (!node->is_map()) fail(node->where, "behavior", "expected a map of behaviour parameters");
  std::size_t count = 0;
  const BehaviorParamInfo* table = behavior_param_table(&count);
  std::vector<std::string> known;
  for (std::size_t i = 0; i < count; ++i) known.emplace_back(table[i].key);
  for (const Node& entry : node->children) {
    const std::string path = "behavior." + entry.key;
    if (!find_behavior_param(entry.key)) {
      const std::string guess = nearest(entry.key, known);
      fail(entry.key_where, path,
           "unknown behaviour parameter '" + entry.key + "'" +
               (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    }
    const double value = to_number(entry, path, Bounds::any());
    const std::string why = set_behavior_param(params, entry.key, value);
    if (!why.empty()) fail(entry.where, path, why);
  }
  const std::string why = check_behavior_params(params);
  if (!why.empty()) fail(node->where, "behavior", why);
}

/// Reads a range [min, max] (each within `bounds`, then scaled); false if the key is absent.
bool read_range_value(MapReader& parent, const std::string& key, Range& out, double scale = 1.0) {
  const Node* n = parent.take(key);
  if (!n || n->is_null()) return false;
  const std::string path = parent.child_path(key);
  if (!n->is_seq() || n->children.size() != 2) fail(n->where, path, "expected a range [min, max]");
  Range range;
  range.min = to_number(n->children[0], path + ".0", table_bounds(path + ".0")) * scale;
  range.max = to_number(n->children[1], path + ".1", table_bounds(path + ".1")) * scale;
  if (range.min > range.max) fail(n->where, path, "min exceeds max");
  out = range;
  return true;
}

void read_range(MapReader& parent, const std::string& key, std::optional<Range>& out,
                double scale) {
  Range range;
  if (read_range_value(parent, key, range, scale)) out = range;
}

void read_floor_randomisation(MapReader& parent, FloorRandomisation& f) {
  MapReader r(or_empty(parent.take("floor")), parent.child_path("floor"));
  r.integer("patches", f.patches);
  read_range_value(r, "patch_size_m", f.patch_size_m);
  read_range_value(r, "patch_mu", f.patch_mu);
  r.integer("bumps", f.bumps);
  r.number("bump_radius_m", f.bump_radius_m);
  read_range_value(r, "bump_hold_force_n", f.bump_hold_force_n);
  r.finish();
}

void read_experiment(MapReader& top, ExperimentConfig& exp) {
  MapReader r(or_empty(top.take("experiment")), "experiment");
  r.text("name", exp.name);
  r.integer("trials", exp.trials);
  r.unsigned64("seed", exp.seed);
  r.number("time_limit_s", exp.time_limit_s);
  r.number("metrics_sample_s", exp.metrics_sample_s);

  MapReader s(or_empty(r.take("stop")), "experiment.stop");
  int kind = static_cast<int>(exp.stop.kind);
  s.choice("kind", {"box_touches_goal", "centroid_within_px", "robot_docked"}, kind);
  exp.stop.kind = static_cast<StopKind>(kind);
  s.number("within_px", exp.stop.within_px);
  s.boolean("or_touches", exp.stop.or_touches);
  s.finish();

  MapReader o(or_empty(r.take("observer_outage")), "experiment.observer_outage");
  o.number("start_s", exp.observer_outage.start_s);
  o.number("duration_s", exp.observer_outage.duration_s);  // absent: the rest of the trial
  o.finish();

  MapReader d(or_empty(r.take("randomise")), "experiment.randomise");
  Randomisation& rnd = exp.randomise;
  const double deg = kPi / 180.0;
  read_range(d, "box_x_m", rnd.box_x, 1.0);
  read_range(d, "box_y_m", rnd.box_y, 1.0);
  read_range(d, "box_theta_deg", rnd.box_theta, deg);
  read_range(d, "goal_x_m", rnd.goal_x, 1.0);
  read_range(d, "goal_y_m", rnd.goal_y, 1.0);
  read_range(d, "robot_x_m", rnd.robot_x, 1.0);
  read_range(d, "robot_y_m", rnd.robot_y, 1.0);
  read_range(d, "robot_theta_deg", rnd.robot_theta, deg);
  d.boolean("dock_robots_behind_box", rnd.dock_robots_behind_box);
  d.number("min_clearance_m", rnd.min_clearance_m);
  read_floor_randomisation(d, rnd.floor);
  d.finish();
  r.finish();
}

void read_timing(MapReader& top, TimingConfig& timing) {
  MapReader r(or_empty(top.take("timing")), "timing");
  r.number("physics_hz", timing.physics_hz);
  r.number("control_hz", timing.control_hz);
  r.finish();
}

void read_link(MapReader& top, LinkFaults& link) {
  MapReader r(or_empty(top.take("link")), "link");
  r.number("loss", link.loss);
  r.number("duplicate", link.duplicate);
  r.number("reorder", link.reorder);
  r.number("delay_s", link.delay_s);
  r.number("reorder_hold_s", link.reorder_hold_s);
  r.finish();
}

}  // namespace

void decode_sensing(const Node& root, Scenario& out) {
  MapReader top(root, "");
  read_overhead(top, out.arena, out.overhead);
  read_eye(top, out.eye);
  read_observer(top, out.observer, out.experiment.observer);
  read_behavior(top, out.behavior);
  read_experiment(top, out.experiment);
  read_timing(top, out.timing);
  read_link(top, out.link);
}

Scenario decode_scenario(const Node& root) {
  // Unknown top-level groups first: a misspelt group would otherwise silently take defaults.
  MapReader top(root, "");
  for (const char* group : {"arena", "floor", "box", "goal", "robot_model", "robots", "overhead",
                            "eye", "observer", "behavior", "experiment", "timing", "link"}) {
    top.take(group);
  }
  top.finish();
  Scenario out;
  decode_world(root, out);
  decode_sensing(root, out);
  return out;
}

}  // namespace coop::sim::detail
