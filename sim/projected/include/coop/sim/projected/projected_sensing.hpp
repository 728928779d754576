// Projected sensing: the Observer's points and the robot eye's red-blob reading computed from the
// camera models and the scene's geometry, with no frame drawn (`observer.mode: projected`,
// `eye.mode: projected`; docs/cameras.md). The rendered pipeline is the reference; the
// equivalence test (tests/projected/) holds these to it.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "coop/observer/detector.hpp"
#include "coop/observer/marker_size.hpp"
#include "coop/platform/types.hpp"
#include "coop/sim/projected/solids.hpp"
#include "coop/sim/render/camera_model.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"

namespace coop::sim::projected {

/// The Observer without pixels. Per snapshot: each marker's, the goal's and each robot LED's
/// visible faces projected through the webcam model (lens included), minus what nearer solids
/// hide; then the pixel Observer's rules: a blob under min_blob_area_px is not seen, two markers
/// whose boxes are as near as the detector's merge gap are one blob, split in two with
/// split_blob when it is as large as the size map says two markers are, and the labels kept
/// on their ends by observer::MarkerLabels. Each point then gets the pixel detector's error as
/// measured on rendered frames (docs/experiments.md, "The projected error model"): a part that
/// stays while the point stays (observer.projected_noise_px, renewed over
/// projected_noise_corr_px of movement) and a per-frame part (projected_noise_frame_px).
class ProjectedObserver {
 public:
  /// `sizes` builds the marker size map; called once, the first time two markers merge (it
  /// costs about as much as a trial's every other frame).
  ProjectedObserver(const Scenario& scenario, const render::CameraModel& camera,
                    std::function<observer::MarkerSizeMap()> sizes, std::uint64_t noise_seed,
                    observer::DetectorOptions options = {});
  observer::Detections detect(const WorldSnapshot& snapshot, std::uint32_t seq, double stamp_s);
  /// The same without the noise and without touching the labels' or the noise's state: the
  /// blobs the geometry gives (tests).
  observer::Detections detect_exact(const WorldSnapshot& snapshot);

 private:
  /// One point's error between frames: where it was and the part that stays with it.
  struct PointError {
    bool valid = false;
    cv::Point2d at;
    cv::Point2d grid;
  };
  void measure(const WorldSnapshot& snapshot, observer::Detections& d,
               std::vector<observer::Blob>& red);
  void add_error(observer::Blob& b, PointError& e);

  const Scenario& scenario_;
  render::CameraModel camera_;
  std::function<observer::MarkerSizeMap()> build_sizes_;
  observer::MarkerSizeMap sizes_;
  bool have_sizes_ = false;
  observer::DetectorOptions options_;
  observer::MarkerLabels labels_;
  std::mt19937_64 rng_;
  std::vector<PointError> errors_;  ///< markers A and B, the goal, the robots
};

/// The robot eye's red-blob reading without pixels: the markers' visible faces projected
/// through the eye's model (pinhole or the equisolid wide lens), minus what other robots, the
/// goal and the box hide, as the pixel counts detect_red_blob would find: red pixels, the
/// largest marker's area and centroid; dark when the lens is pressed against something.
class ProjectedEye {
 public:
  explicit ProjectedEye(const Scenario& scenario);
  ~ProjectedEye();
  /// Fills `frame` (size, no pixels, `red_scan`) for snapshot.robots[robot_index].
  void read(const WorldSnapshot& snapshot, int robot_index, ImageRgb& frame) const;

 private:
  struct Lens;
  const Scenario& scenario_;
  std::unique_ptr<Lens> lens_;
  // The scene of the last snapshot read (every eye of one tick looks at the same one).
  mutable std::vector<Solid> solids_;
  mutable WorldSnapshot cached_;  ///< the snapshot solids_ is of
  mutable bool have_cache_ = false;
};

}  // namespace coop::sim::projected
