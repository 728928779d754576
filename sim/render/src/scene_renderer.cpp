#include "coop/sim/render/scene_renderer.hpp"

#include "coop/sim/render/eye_lens.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "coop/sim/geometry.hpp"
#include "gl.hpp"
#include "lens.hpp"
#include "overhead_region.hpp"
#include "scene_meshes.hpp"

namespace coop::sim::render {
namespace {

// OpenCV camera frame → GL clip space for a target of w × h pixels. Pixel centres: OpenCV's u
// is GL's window x − 0.5. The y axis is not flipped, so GL's first row (the first row
// glReadPixels returns) is the image's top row, as OpenCV expects.
cv::Matx44d projection(const cv::Matx33d& K, int w, int h, double n, double f) {
  return cv::Matx44d(2.0 * K(0, 0) / w, 0.0, 2.0 * (K(0, 2) + 0.5) / w - 1.0, 0.0,  //
                     0.0, 2.0 * K(1, 1) / h, 2.0 * (K(1, 2) + 0.5) / h - 1.0, 0.0,  //
                     0.0, 0.0, (f + n) / (f - n), -2.0 * f * n / (f - n),           //
                     0.0, 0.0, 1.0, 0.0);
}

cv::Matx44d view(const CameraModel& cam) {
  const cv::Matx33d& R = cam.R;
  const cv::Vec3d& t = cam.tvec;
  return cv::Matx44d(R(0, 0), R(0, 1), R(0, 2), t[0], R(1, 0), R(1, 1), R(1, 2), t[1], R(2, 0),
                     R(2, 1), R(2, 2), t[2], 0.0, 0.0, 0.0, 1.0);
}

cv::Matx44d pose_matrix(const Pose2& p) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return cv::Matx44d(c, -s, 0.0, p.x, s, c, 0.0, p.y, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
}

struct Light {
  float dir[3];
  float ambient, diffuse;
};

// One light from above and slightly to the side; the diffuse gain makes an upward face exactly
// its own colour (see the vertex shader).
Light make_light() {
  const double lx = 0.25, ly = 0.35, lz = 0.90, n = std::sqrt(lx * lx + ly * ly + lz * lz);
  const double ambient = 0.5;
  return Light{{static_cast<float>(lx / n), static_cast<float>(ly / n), static_cast<float>(lz / n)},
               static_cast<float>(ambient),
               static_cast<float>((1.0 - ambient) / (lz / n))};
}

// Padding of a moving object's screen rectangle, pixels: covers float rounding in GL's transform
// (the rectangles come from double-precision corners of the object's bounding box).
constexpr int kRegionPadPx = 2;
// A separate scissored pass re-runs every vertex of the scene: about this many pixels' worth.
constexpr double kPassCostPx = 40000.0;
// Above this share of the pinhole view a whole frame is as cheap as the regions.
constexpr double kMaxRegionShare = 0.5;

bool same_pose(const Pose2& a, const Pose2& b) {
  return a.x == b.x && a.y == b.y && a.theta == b.theta;
}

}  // namespace

struct SceneRenderer::Impl {
  RenderContext::Impl& gl;
  Scenario scenario;
  CameraModel overhead;
  // The lens map costs tens of milliseconds: built on first use, so eye-only users skip it.
  std::unique_ptr<LensWarp> lens_warp;
  std::unique_ptr<SensorNoise> noise_field;  // also built on first use
  std::uint64_t noise_seed;
  RenderTarget overhead_target;
  EyeLensMap eye_lens;                    // the eyes' lens: source pinhole → eye image
  std::vector<RenderTarget> eye_targets;  // one per robot, created on first use
  cv::Mat eye_source_rgba, eye_rgba;
  std::vector<std::uint32_t> eye_seq;
  std::vector<Checkerboard> boards;
  std::vector<FloorPatch> patches;
  Mesh solids, decals, box, box_patches, goal;
  Bounds3 box_bounds, robot_bounds;   // object frames, for the moving objects' screen rectangles
  std::uint64_t statics_version = 0;  // bumped whenever a mesh that stands still changes
  struct RobotMesh {
    Rgb8 led{0, 0, 0};
    Mesh mesh;
  };
  std::vector<RobotMesh> robots;  // per snapshot index, rebuilt when its LED colour changes
  // The overhead camera's last pinhole view (RGBA), its lens warp (RGBA) and the noise-free frame
  // (BGR). A frame redraws only the regions the box and robots left or entered; `kept` says
  // which frame the images hold, and they are reused only when what stands still is the same.
  cv::Mat rgba, warped, bgr;
  struct Kept {
    bool valid = false;
    bool draw_box = false, draw_robots = false, lens = false;
    std::uint64_t statics = 0;
    Pose2 goal;
    std::vector<cv::Rect> moving;  // the box's and robots' pinhole rectangles in that frame
  } kept;
  OverheadRedraw redraw;
  Light light = make_light();
  // The last lazy frame: the noise window it drew, or the whole noisy frame (blur needs it).
  LazyOverheadFrame lazy;
  bool lazy_noise = false, lazy_whole = false;
  cv::Rect lazy_window;
  cv::Mat lazy_frame;
  // Which half-resolution samples of bgr the caller's table marks, and the rectangles of bgr
  // changed since they were looked at.
  struct Run {
    int begin, end;  // half-resolution columns begin … end − 1
  };
  struct Candidates {
    const void* key = nullptr;
    cv::Mat marked;                      // 8UC1, half size
    std::vector<std::vector<Run>> runs;  // per row: the marked samples, left to right
    std::vector<Run> scratch;
    std::vector<cv::Rect> changed;
    bool all_changed = true;
  } cand;

  Impl(RenderContext& context, const Scenario& sc, std::uint64_t seed)
      : gl(context.impl()),
        scenario(sc),
        overhead(overhead_camera_model(sc.overhead)),
        noise_seed(seed),
        eye_lens(sc.eye) {
    gl.make_current();
    solids = Mesh(build_static_solids(sc).vertices());
    const MeshBuilder box_solid = build_box(sc.box), box_marks = build_box_patches(sc.box);
    box = Mesh(box_solid.vertices());
    box_patches = Mesh(box_marks.vertices());
    box_bounds.add(box_solid.vertices());
    box_bounds.add(box_marks.vertices());
    robot_bounds.add(build_robot(sc.robot_model, Rgb8{0, 0, 0}).vertices());
    goal = Mesh(build_goal(sc.goal).vertices());
    rebuild_decals();
  }

  const LensWarp& lens() {
    if (!lens_warp) lens_warp = std::make_unique<LensWarp>(overhead);
    return *lens_warp;
  }

  SensorNoise& noise() {
    if (!noise_field)
      noise_field = std::make_unique<SensorNoise>(cv::Size(overhead.width_px, overhead.height_px),
                                                  scenario.overhead.noise_sd, noise_seed);
    return *noise_field;
  }

  void rebuild_decals() {
    gl.make_current();
    decals = Mesh(build_floor_decals(scenario, boards, patches).vertices());
    ++statics_version;
  }

  void set_model(const cv::Matx44d& view_proj, const cv::Matx44d& model) {
    const cv::Matx44d mvp = view_proj * model;
    float m[16], r[9];
    for (int c = 0; c < 4; ++c)
      for (int row = 0; row < 4; ++row) m[c * 4 + row] = static_cast<float>(mvp(row, c));
    for (int c = 0; c < 3; ++c)
      for (int row = 0; row < 3; ++row) r[c * 3 + row] = static_cast<float>(model(row, c));
    glUniformMatrix4fv(gl.u_mvp, 1, GL_FALSE, m);
    glUniformMatrix3fv(gl.u_rot, 1, GL_FALSE, r);
  }

  const Mesh& robot_mesh(std::size_t i, Rgb8 led) {
    if (robots.size() <= i) robots.resize(i + 1);
    RobotMesh& r = robots[i];
    const bool same = r.led.r == led.r && r.led.g == led.g && r.led.b == led.b;
    if (r.mesh.empty() || !same) {
      r.led = led;
      r.mesh = Mesh(build_robot(scenario.robot_model, led).vertices());
    }
    return r.mesh;
  }

  // Draws the whole scene with the current target bound. Decals (coplanar with what they lie on)
  // go in a second pass pulled towards the camera by a polygon offset, so nothing is lifted
  // and projections stay exact.
  void draw(const cv::Matx44d& view_proj, const WorldSnapshot& snap, bool draw_box,
            bool draw_robots) {
    glUseProgram(gl.program);
    glUniform3fv(gl.u_light, 1, light.dir);
    glUniform1f(gl.u_ambient, light.ambient);
    glUniform1f(gl.u_diffuse, light.diffuse);
    glClearColor(0.47f, 0.47f, 0.49f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const cv::Matx44d identity = cv::Matx44d::eye();
    set_model(view_proj, pose_matrix(snap.goal));
    goal.draw();
    const cv::Matx44d box_model = pose_matrix(snap.box.pose);
    if (draw_box) {
      set_model(view_proj, box_model);
      box.draw();
    }
    if (draw_robots) {
      for (std::size_t i = 0; i < snap.robots.size(); ++i) {
        set_model(view_proj, pose_matrix(snap.robots[i].pose));
        robot_mesh(i, snap.robots[i].top_led).draw();
      }
    }
    // The floor and walls last: what stands on the floor hides part of them, and fragments that
    // fail the depth test are cheaper than ones drawn over.
    set_model(view_proj, identity);
    solids.draw();
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-1.0f, -2.0f);
    set_model(view_proj, identity);
    decals.draw();
    if (draw_box) {
      set_model(view_proj, box_model);
      box_patches.draw();
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glBindVertexArray(0);
  }

  cv::Matx44d overhead_view_proj() {
    const cv::Size size = lens().pinhole_size();
    return projection(lens().pinhole_K(), size.width, size.height, overhead.near_m,
                      overhead.far_m) *
           view(overhead);
  }

  // Draws the pinhole view into the overhead target and reads it back into `rgba`: all of it
  // (whole), or only `rects` (scissored; the rest of `rgba` is kept).
  void draw_pinhole(const cv::Matx44d& vp, const WorldSnapshot& snap, const OverheadOptions& opt,
                    const std::vector<cv::Rect>& rects, bool whole) {
    const cv::Size size = lens().pinhole_size();
    gl.make_current();
    if (overhead_target.width() == 0) overhead_target = RenderTarget(size.width, size.height);
    overhead_target.bind();
    rgba.create(size, CV_8UC4);
    if (whole) {
      draw(vp, snap, opt.draw_box, opt.draw_robots);
      overhead_target.read_rgba(rgba.data);
      return;
    }
    // GL's window rows are the image's rows (the projection does not flip y).
    glEnable(GL_SCISSOR_TEST);
    for (const cv::Rect& r : rects) {
      glScissor(r.x, r.y, r.width, r.height);
      draw(vp, snap, opt.draw_box, opt.draw_robots);
      overhead_target.read_rgba_rect(r.x, r.y, r.width, r.height, rgba.data, size.width);
    }
    glDisable(GL_SCISSOR_TEST);  // the eyes draw and clear their whole targets
  }

  const cv::Mat& render_pinhole(const WorldSnapshot& snap, const OverheadOptions& opt) {
    draw_pinhole(overhead_view_proj(), snap, opt, {}, true);
    kept.valid = false;  // rgba no longer matches warped and bgr
    return rgba;
  }

  std::vector<cv::Rect> moving_rects(const cv::Matx44d& vp, const WorldSnapshot& snap,
                                     const OverheadOptions& opt) {
    const cv::Size size = lens().pinhole_size();
    std::vector<cv::Rect> out;
    if (opt.draw_box)
      out.push_back(screen_rect(vp, pose_matrix(snap.box.pose), box_bounds, overhead.near_m, size,
                                kRegionPadPx));
    if (opt.draw_robots)
      for (const RobotSnapshot& r : snap.robots)
        out.push_back(screen_rect(vp, pose_matrix(r.pose), robot_bounds, overhead.near_m, size,
                                  kRegionPadPx));
    return out;
  }

  // Above this many changed rectangles the candidates are looked at again everywhere.
  static constexpr std::size_t kMaxChanged = 256;

  void changed(const cv::Rect& frame_rect) {
    if (cand.all_changed) return;
    if (cand.changed.size() >= kMaxChanged) {
      cand.all_changed = true;
      cand.changed.clear();
      return;
    }
    cand.changed.push_back(frame_rect);
  }

  // rgba (changed in `rects`, or whole) → bgr, the noise-free frame.
  void finish_frame(const std::vector<cv::Rect>& rects, bool whole, bool lens_on) {
    if (whole) {
      cand.all_changed = true;
      cand.changed.clear();
    }
    const LensWarp& lw = lens();
    if (lens_on && !lw.identity()) {
      if (whole) {
        lw.apply(rgba, warped);
        cv::cvtColor(warped, bgr, cv::COLOR_RGBA2BGR);
        return;
      }
      // Only the frame pixels whose bilinear taps read a changed pinhole pixel.
      for (const cv::Rect& r : rects) {
        const cv::Rect o = lw.affected(r);
        if (o.empty()) continue;
        changed(o);
        lw.apply(rgba, warped, o);
        cv::Mat dst = bgr(o);
        cv::cvtColor(warped(o), dst, cv::COLOR_RGBA2BGR);
      }
    } else if (lw.identity()) {
      if (whole) {
        cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
        return;
      }
      for (const cv::Rect& r : rects) {
        changed(r);
        cv::Mat dst = bgr(r);
        cv::cvtColor(rgba(r), dst, cv::COLOR_RGBA2BGR);
      }
    } else {
      // No lens asked for on a distorted camera: the central frame-sized crop of the pinhole
      // view.
      const cv::Matx33d& K = lw.pinhole_K();
      const cv::Point corner(static_cast<int>(std::lround(K(0, 2) - overhead.K(0, 2))),
                             static_cast<int>(std::lround(K(1, 2) - overhead.K(1, 2))));
      const cv::Rect roi = cv::Rect(corner, cv::Size(overhead.width_px, overhead.height_px)) &
                           cv::Rect(0, 0, rgba.cols, rgba.rows);
      if (whole) {
        bgr.create(overhead.height_px, overhead.width_px, CV_8UC3);
        bgr.setTo(cv::Scalar::all(0));
        cv::Mat dst = bgr(roi - corner);
        cv::cvtColor(rgba(roi), dst, cv::COLOR_RGBA2BGR);
        return;
      }
      for (const cv::Rect& r : rects) {
        const cv::Rect part = r & roi;
        if (part.empty()) continue;
        changed(part - corner);
        cv::Mat dst = bgr(part - corner);
        cv::cvtColor(rgba(part), dst, cv::COLOR_RGBA2BGR);
      }
    }
  }

  // Brings rgba and bgr to this snapshot: the regions where the box and robots were in the kept
  // frame or are now, or the whole view when anything else changed.
  void update_overhead(const WorldSnapshot& snap, const OverheadOptions& opt) {
    const cv::Matx44d vp = overhead_view_proj();
    std::vector<cv::Rect> moving = moving_rects(vp, snap, opt);
    bool whole = !(opt.incremental && kept.valid && kept.draw_box == opt.draw_box &&
                   kept.draw_robots == opt.draw_robots && kept.lens == opt.lens &&
                   kept.statics == statics_version && same_pose(kept.goal, snap.goal));
    std::vector<cv::Rect> dirty;
    if (!whole) {
      dirty = kept.moving;
      dirty.insert(dirty.end(), moving.begin(), moving.end());
      dirty = merge_rects(std::move(dirty), kPassCostPx);
      whole = total_area(dirty) > kMaxRegionShare * lens().pinhole_size().area();
    }
    kept.valid = false;  // until the images are consistent again (an exception may leave them)
    draw_pinhole(vp, snap, opt, dirty, whole);
    finish_frame(dirty, whole, opt.lens);
    ++redraw.frames;
    redraw.whole_frames += whole ? 1 : 0;
    redraw.pinhole_px += whole ? lens().pinhole_size().area() : total_area(dirty);
    kept.valid = true;
    kept.draw_box = opt.draw_box;
    kept.draw_robots = opt.draw_robots;
    kept.lens = opt.lens;
    kept.statics = statics_version;
    kept.goal = snap.goal;
    kept.moving = std::move(moving);
  }

  // Brings cand.marked and cand.runs to bgr and `marks`: the samples (2x, 2y) of the changed
  // rectangles.
  void update_candidates(const void* key, const std::function<bool(const std::uint8_t*)>& marks) {
    const cv::Size half(cvRound(bgr.cols * 0.5), cvRound(bgr.rows * 0.5));
    if (cand.key != key || cand.marked.size() != half) {
      cand.key = key;
      cand.all_changed = true;
    }
    if (cand.all_changed) {
      cand.marked.create(half, CV_8UC1);
      cand.runs.assign(static_cast<std::size_t>(half.height), {});
      cand.changed.assign(1, cv::Rect(cv::Point(0, 0), bgr.size()));
      cand.all_changed = false;
    }
    for (const cv::Rect& r : cand.changed) {
      // The samples inside r: rows and columns 2k with r.y <= 2k < r.y + r.height.
      const int y0 = (r.y + 1) / 2, y1 = std::min(half.height, (r.y + r.height + 1) / 2);
      const int x0 = (r.x + 1) / 2, x1 = std::min(half.width, (r.x + r.width + 1) / 2);
      if (x0 >= x1) continue;
      for (int y = y0; y < y1; ++y) {
        const std::uint8_t* p = bgr.ptr<std::uint8_t>(2 * y) + 6 * x0;
        std::uint8_t* mark = cand.marked.ptr<std::uint8_t>(y);
        // Flat faces repeat one colour along a row: ask once per run.
        int last = -1;
        std::uint8_t last_mark = 0;
        for (int x = x0; x < x1; ++x, p += 6) {
          const int colour = p[0] | p[1] << 8 | p[2] << 16;
          if (colour != last) {
            last = colour;
            last_mark = marks(p) ? 1 : 0;
          }
          mark[x] = last_mark;
        }
        respan(cand.runs[static_cast<std::size_t>(y)], mark, x0, x1);
      }
    }
    cand.changed.clear();
  }

  // A row's runs after its marks changed in columns x0 … x1 − 1: the old runs outside, the
  // marks inside, touching runs joined.
  void respan(std::vector<Run>& runs, const std::uint8_t* mark, int x0, int x1) {
    std::vector<Run>& out = cand.scratch;
    out.clear();
    auto add = [&out](int begin, int end) {
      if (begin >= end) return;
      if (!out.empty() && out.back().end == begin)
        out.back().end = end;
      else
        out.push_back(Run{begin, end});
    };
    std::size_t i = 0;
    for (; i < runs.size() && runs[i].begin < x0; ++i)
      add(runs[i].begin, std::min(runs[i].end, x0));
    for (int x = x0; x < x1;) {
      while (x < x1 && !mark[x]) ++x;
      const int begin = x;
      while (x < x1 && mark[x]) ++x;
      add(begin, x);
    }
    for (i = 0; i < runs.size(); ++i)
      if (runs[i].end > x1) add(std::max(runs[i].begin, x1), runs[i].end);
    runs.swap(out);
  }

  RenderTarget& eye_target(int i) {
    if (static_cast<int>(eye_targets.size()) <= i) {
      eye_targets.resize(i + 1);
      eye_seq.resize(i + 1, 0);
    }
    RenderTarget& t = eye_targets[i];
    if (t.width() == 0)
      t = RenderTarget(eye_lens.source_size().width, eye_lens.source_size().height);
    return t;
  }
};

SceneRenderer::SceneRenderer(RenderContext& context, const Scenario& scenario,
                             std::uint64_t noise_seed)
    : impl_(new Impl(context, scenario, noise_seed)) {}

SceneRenderer::~SceneRenderer() {
  // GL objects are deleted with the context current.
  impl_->gl.make_current();
}

void SceneRenderer::add_checkerboard(const Checkerboard& board) {
  impl_->boards.push_back(board);
  impl_->rebuild_decals();
}

void SceneRenderer::add_floor_patch(const FloorPatch& patch) {
  impl_->patches.push_back(patch);
  impl_->rebuild_decals();
}

void SceneRenderer::clear_extras() {
  impl_->boards.clear();
  impl_->patches.clear();
  impl_->rebuild_decals();
}

const CameraModel& SceneRenderer::overhead_model() const {
  return impl_->overhead;
}

PinholeView SceneRenderer::overhead_pinhole_view() const {
  return PinholeView{impl_->lens().pinhole_K(), impl_->lens().pinhole_size()};
}

const OverheadRedraw& SceneRenderer::overhead_redraw() const {
  return impl_->redraw;
}

const Scenario& SceneRenderer::scenario() const {
  return impl_->scenario;
}

const cv::Mat& SceneRenderer::render_overhead_rgba(const WorldSnapshot& snapshot,
                                                   const OverheadOptions& options) {
  return impl_->render_pinhole(snapshot, options);
}

void SceneRenderer::render_overhead(const WorldSnapshot& snapshot, cv::Mat& out,
                                    const OverheadOptions& options) {
  Impl& m = *impl_;
  m.update_overhead(snapshot, options);
  // The noise changes every frame: applied to a copy, never to the kept frame.
  if (options.noise && m.scenario.overhead.blur_sigma_px > 0.0) {
    cv::GaussianBlur(m.bgr, out, cv::Size(0, 0), m.scenario.overhead.blur_sigma_px);
    if (m.noise().active()) m.noise().apply(out, out);
  } else if (options.noise && m.noise().active()) {
    m.noise().apply(m.bgr, out);
  } else {
    m.bgr.copyTo(out);
  }
}

const LazyOverheadFrame& SceneRenderer::render_overhead_lazy(const WorldSnapshot& snapshot,
                                                             const OverheadOptions& options) {
  Impl& m = *impl_;
  m.lazy.renderer_ = this;
  m.lazy_noise = m.lazy_whole = false;
  if (options.noise && m.scenario.overhead.blur_sigma_px > 0.0) {
    render_overhead(snapshot, m.lazy_frame, options);  // the blur reads every pixel
    m.lazy_whole = true;
    return m.lazy;
  }
  m.update_overhead(snapshot, options);
  if (options.noise && m.noise().active()) {
    m.lazy_noise = true;
    m.lazy_window = m.noise().next_window(m.bgr.size());
  }
  return m.lazy;
}

cv::Size LazyOverheadFrame::size() const {
  const auto& m = *renderer_->impl_;
  return m.lazy_whole ? m.lazy_frame.size() : m.bgr.size();
}

void LazyOverheadFrame::half(cv::Mat& out) const {
  const auto& m = *renderer_->impl_;
  if (m.lazy_noise)
    m.noise_field->apply_half(m.bgr, m.lazy_window, out);
  else
    cv::resize(m.lazy_whole ? m.lazy_frame : m.bgr, out, cv::Size(), 0.5, 0.5, cv::INTER_NEAREST);
}

void LazyOverheadFrame::region(const cv::Rect& r, cv::Mat& out) const {
  const auto& m = *renderer_->impl_;
  if (m.lazy_noise)
    m.noise_field->apply_region(m.bgr, m.lazy_window, r, out);
  else
    out = (m.lazy_whole ? m.lazy_frame : m.bgr)(r);
}

cv::Size LazyOverheadFrame::half_size() const {
  const cv::Size s = size();
  return cv::Size(cvRound(s.width * 0.5), cvRound(s.height * 0.5));
}

bool LazyOverheadFrame::lazy_noise() const {
  return renderer_->impl_->lazy_noise;
}

int LazyOverheadFrame::noise_up() const {
  const auto& m = *renderer_->impl_;
  return m.lazy_noise ? m.noise_field->up() : 0;
}

int LazyOverheadFrame::noise_down() const {
  const auto& m = *renderer_->impl_;
  return m.lazy_noise ? m.noise_field->down() : 0;
}

bool LazyOverheadFrame::noise_draws(std::vector<cv::Vec3s>& out) const {
  const auto& m = *renderer_->impl_;
  out.clear();
  if (m.lazy_noise) out = m.noise_field->draws();
  return !out.empty();
}

bool LazyOverheadFrame::half_candidates(const void* key,
                                        const std::function<bool(const std::uint8_t*)>& marks,
                                        std::vector<cv::Point>& at, cv::Mat& values) const {
  auto& m = *renderer_->impl_;
  if (!m.lazy_noise) return false;
  m.update_candidates(key, marks);
  at.clear();
  for (int y = 0; y < m.cand.marked.rows; ++y)
    for (const SceneRenderer::Impl::Run& run : m.cand.runs[static_cast<std::size_t>(y)])
      for (int x = run.begin; x < run.end; ++x) at.emplace_back(x, y);
  m.noise_field->apply_half_points(m.bgr, m.lazy_window, at, values);
  return true;
}

void LazyOverheadFrame::whole(cv::Mat& out) const {
  region(cv::Rect(cv::Point(0, 0), size()), out);
  if (!renderer_->impl_->lazy_noise) out = out.clone();
}

cv::Mat SceneRenderer::render_overhead(const WorldSnapshot& snapshot,
                                       const OverheadOptions& options) {
  cv::Mat out;
  render_overhead(snapshot, out, options);
  return out;
}

CameraModel SceneRenderer::eye_model(const WorldSnapshot& snapshot, int robot_index) const {
  return eye_camera_model(impl_->scenario.eye, impl_->scenario.robot_model,
                          snapshot.robots.at(static_cast<std::size_t>(robot_index)).pose);
}

bool SceneRenderer::eye_blocked(const WorldSnapshot& snap, int robot_index) const {
  return render::eye_blocked(impl_->scenario, snap, robot_index);
}

void SceneRenderer::render_eye(const WorldSnapshot& snap, int robot_index, ImageRgb& out) {
  Impl& m = *impl_;
  const EyeCameraConfig& eye = m.scenario.eye;
  RenderTarget& target = m.eye_target(robot_index);
  out.width_px = eye.width_px;
  out.height_px = eye.height_px;
  out.rgb.resize(static_cast<std::size_t>(eye.width_px) * eye.height_px * 3);
  out.stamp_s = snap.time_s;
  out.seq = ++m.eye_seq[static_cast<std::size_t>(robot_index)];
  if (eye_blocked(snap, robot_index)) {
    for (std::size_t i = 0; i < out.rgb.size(); i += 3) {
      out.rgb[i] = kBlockedEyeColour.r;
      out.rgb[i + 1] = kBlockedEyeColour.g;
      out.rgb[i + 2] = kBlockedEyeColour.b;
    }
    return;
  }
  m.gl.make_current();
  target.bind();
  const CameraModel cam = eye_model(snap, robot_index);
  const cv::Matx44d vp =
      projection(cam.K, cam.width_px, cam.height_px, cam.near_m, cam.far_m) * view(cam);
  // The robot's own body is behind the lens plane, so drawing all robots is correct.
  m.draw(vp, snap, true, true);
  cv::Mat rgb(eye.height_px, eye.width_px, CV_8UC3, out.rgb.data());
  if (m.eye_lens.pinhole()) {
    m.eye_source_rgba.create(cam.height_px, cam.width_px, CV_8UC4);
    target.read_rgba(m.eye_source_rgba.data);
    cv::cvtColor(m.eye_source_rgba, rgb, cv::COLOR_RGBA2RGB);
    return;
  }
  // Read inside a one-pixel frame: the lens's remap then never takes its border path.
  m.eye_source_rgba.create(cam.height_px + 2, cam.width_px + 2, CV_8UC4);
  target.read_rgba_rect(0, 0, cam.width_px, cam.height_px, m.eye_source_rgba.ptr(1, 1),
                        cam.width_px + 2);
  EyeLensMap::replicate_edge(m.eye_source_rgba);
  m.eye_lens.apply_framed(m.eye_source_rgba, m.eye_rgba);
  cv::cvtColor(m.eye_rgba, rgb, cv::COLOR_RGBA2RGB);
}

ImageRgb SceneRenderer::render_eye(const WorldSnapshot& snapshot, int robot_index) {
  ImageRgb out;
  render_eye(snapshot, robot_index, out);
  return out;
}

}  // namespace coop::sim::render
