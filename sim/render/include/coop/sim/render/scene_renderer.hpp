// The simulator's cameras: the Observer's overhead webcam (lens-distorted, noisy BGR frames) and
// each robot's eye (RGB24), drawn with OSMesa from a scenario and a world snapshot.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/platform/types.hpp"
#include "coop/sim/render/camera_model.hpp"
#include "coop/sim/render/render_context.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"

namespace coop::sim::render {

/// A calibration checkerboard lying flat on the floor: squares_x × squares_y squares (so
/// (squares_x − 1) × (squares_y − 1) inner corners for cv::findChessboardCorners) with a white
/// margin around them.
struct Checkerboard {
  int squares_x = 9;
  int squares_y = 7;
  double square_m = 0.08;
  double margin_m = 0.08;  ///< white border around the squares
  /// Centre of the board and the direction of its squares_x side (radians, CCW from +x).
  Pose2 pose;
};

/// A coloured rectangle on the floor: a distractor for the Observer's colour thresholds.
struct FloorPatch {
  Pose2 pose;  ///< centre and rotation
  double size_x_m = 0.10;
  double size_y_m = 0.10;
  Rgb8 colour{170, 60, 50};  ///< red-ish by default
};

/// What one overhead frame shows and how.
struct OverheadOptions {
  bool draw_box = true;  ///< the box and its markers
  bool draw_robots = true;
  bool lens = true;   ///< apply the lens distortion (when the camera has any)
  bool noise = true;  ///< sensor noise and blur as configured
  /// Redraw only where the box and robots were or are (the rest is kept from the previous
  /// frame); false redraws the whole frame. The frames are the same bytes either way.
  bool incremental = true;
};

/// How much of the overhead frames render_overhead redrew (for benchmarks and tests).
struct OverheadRedraw {
  long frames = 0;        ///< render_overhead calls
  long whole_frames = 0;  ///< of which redrawn whole (first frame, something static changed, ...)
  double pinhole_px = 0;  ///< pinhole-view pixels drawn and read back, summed over the frames
};

/// The lens-free image of the camera that the distorted frame is resampled from.
struct PinholeView {
  cv::Matx33d K;  ///< its camera matrix (same focal lengths; centre shifted for the margin)
  cv::Size size;  ///< its size, larger than the frame where barrel distortion needs it
};

class SceneRenderer;

/// One Observer frame whose pixels are made only where they are read: the noise-free frame is
/// drawn as render_overhead draws it, and the sensor noise is added only to the pixels asked
/// for, from this frame's draw of the noise. Every pixel equals render_overhead's frame there.
/// Valid until the renderer's next overhead call.
class LazyOverheadFrame {
 public:
  cv::Size size() const;
  /// Pixel (2x, 2y) at (x, y), as cv::resize(frame, 0.5, INTER_NEAREST) gives it.
  void half(cv::Mat& out) const;
  /// The pixels of `r` (inside the frame).
  void region(const cv::Rect& r, cv::Mat& out) const;
  /// The whole frame.
  void whole(cv::Mat& out) const;
  /// half()'s size.
  cv::Size half_size() const;

  /// Whether the noise is added lazily (not with blur, not without noise), and the largest
  /// change it makes to a channel, upwards and downwards.
  bool lazy_noise() const;
  int noise_up() const;
  int noise_down() const;
  /// With lazy noise: every distinct change the noise makes to a pixel (B, G, R). False (and
  /// `out` empty) without lazy noise or when the noise is too wide to list.
  bool noise_draws(std::vector<cv::Vec3s>& out) const;
  /// With lazy noise: the half-resolution samples whose noise-free colour (BGR bytes)
  /// `marks` accepts, at (x, y) of half(), and their noisy values there (1 × n, BGR 8UC3);
  /// Which samples are marked is kept between frames and asked again
  /// only where the frame changed; a different `key` (one per test) asks everywhere. False
  /// without lazy noise.
  bool half_candidates(const void* key, const std::function<bool(const std::uint8_t*)>& marks,
                       std::vector<cv::Point>& at, cv::Mat& values) const;

 private:
  friend class SceneRenderer;
  const SceneRenderer* renderer_ = nullptr;
};

/// Draws one scenario's scene. Owns one framebuffer per camera (overhead + one per robot eye)
/// in the caller's RenderContext, which must outlive it. Not thread-safe.
class SceneRenderer {
 public:
  /// `noise_seed` drives the overhead camera's sensor noise (same seed → same frames).
  SceneRenderer(RenderContext& context, const Scenario& scenario, std::uint64_t noise_seed = 1);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  void add_checkerboard(const Checkerboard& board);
  void add_floor_patch(const FloorPatch& patch);
  void clear_extras();  ///< removes checkerboards and floor patches

  /// The Observer camera's model: what the frames of render_overhead obey exactly.
  const CameraModel& overhead_model() const;
  /// The undistorted view render_overhead resamples from (equal to the frame without a lens).
  PinholeView overhead_pinhole_view() const;

  /// One Observer frame: BGR 8UC3, overhead_model().width_px × height_px.
  cv::Mat render_overhead(const WorldSnapshot& snapshot, const OverheadOptions& options = {});
  void render_overhead(const WorldSnapshot& snapshot, cv::Mat& out_bgr,
                       const OverheadOptions& options = {});
  /// The same frame (the same draw of the noise), its pixels made on demand.
  const LazyOverheadFrame& render_overhead_lazy(const WorldSnapshot& snapshot,
                                                const OverheadOptions& options = {});
  /// Only the GL part: draws the pinhole view and reads it back; RGBA 8UC4 of
  /// overhead_pinhole_view().size, valid until the next call. (Benchmarks; lens-free tests.)
  const cv::Mat& render_overhead_rgba(const WorldSnapshot& snapshot,
                                      const OverheadOptions& options = {});
  /// Counts since construction.
  const OverheadRedraw& overhead_redraw() const;

  /// The eye of snapshot.robots[robot_index] (the robot's own body is behind the lens).
  CameraModel eye_model(const WorldSnapshot& snapshot, int robot_index) const;
  /// Its frame, RGB24 rows top first; near-black when the lens is pressed against something.
  ImageRgb render_eye(const WorldSnapshot& snapshot, int robot_index);
  void render_eye(const WorldSnapshot& snapshot, int robot_index, ImageRgb& out);
  /// True when the lens is within the near plane of the box, its cubes, the goal, a wall or
  /// another robot: the real camera sees black there, and the near plane would cut the solid.
  bool eye_blocked(const WorldSnapshot& snapshot, int robot_index) const;

  const Scenario& scenario() const;

 private:
  friend class LazyOverheadFrame;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The colour of an eye frame pressed against a surface.
constexpr Rgb8 kBlockedEyeColour{6, 6, 5};

}  // namespace coop::sim::render
