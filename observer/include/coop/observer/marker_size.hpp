// How large one box marker should look at each place in the Observer's image: what lets the
// Observer tell one marker from two that touch or overlap. Built from the camera calibration and
// the marker's real size, so it serves a real webcam as well as the simulator's.
#pragma once

#include <opencv2/core.hpp>

#include "coop/observer/floor_mapper.hpp"

namespace coop::observer {

/// Expected area (pixels²) of one marker's silhouette, on a coarse grid over the image.
class MarkerSizeMap {
 public:
  MarkerSizeMap() = default;
  /// `areas_px2`: one CV_32F cell per `cell_px` × `cell_px` block of the image; 0 = unknown.
  MarkerSizeMap(cv::Mat areas_px2, int cell_px);

  /// The expected area at an image position, pixels²; 0 where unknown or the map is empty.
  double area_at(cv::Point2d px) const;
  bool empty() const { return areas_.empty(); }

 private:
  cv::Mat areas_;
  int cell_px_ = 1;
};

/// The map for a marker that fits in a cube of side `marker_size_m` whose centre is
/// `centre_height_m` above the floor (a cube marker standing on the floor: s/2; a patch on the
/// box top and its side: the box height − s/2). Each cell holds the projected area of that cube's
/// convex silhouette where the cell's centre ray meets the plane of the cube's centre: the
/// largest area one marker can show there.
MarkerSizeMap build_marker_size_map(const FloorMapper& mapper, cv::Size image, double marker_size_m,
                                    double centre_height_m, int cell_px = 32);

}  // namespace coop::observer
