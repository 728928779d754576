#include "coop/observer/marker_size.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace coop::observer {

MarkerSizeMap::MarkerSizeMap(cv::Mat areas_px2, int cell_px)
    : areas_(std::move(areas_px2)), cell_px_(cell_px) {
  if (areas_.type() != CV_32F || cell_px_ < 1)
    throw std::invalid_argument("MarkerSizeMap: needs CV_32F cells and cell_px >= 1");
}

double MarkerSizeMap::area_at(cv::Point2d px) const {
  if (areas_.empty()) return 0.0;
  const int col = std::clamp(static_cast<int>(px.x) / cell_px_, 0, areas_.cols - 1);
  const int row = std::clamp(static_cast<int>(px.y) / cell_px_, 0, areas_.rows - 1);
  return areas_.at<float>(row, col);
}

namespace {

constexpr int kYaws = 6;  // a quarter turn in 15° steps: the silhouette repeats after that

/// The corners of a cube of side s centred at c, at each of kYaws headings (8 per heading).
std::vector<cv::Point3d> turned_cube_corners(cv::Point3d c, double s) {
  std::vector<cv::Point3d> out;
  for (int k = 0; k < kYaws; ++k) {
    const double yaw = k * (0.5 * CV_PI / kYaws), cy = std::cos(yaw), sy = std::sin(yaw);
    for (int i = 0; i < 8; ++i) {
      const double u = ((i & 1) ? 0.5 : -0.5) * s, v = ((i & 2) ? 0.5 : -0.5) * s;
      out.emplace_back(c.x + cy * u - sy * v, c.y + sy * u + cy * v,
                       c.z + ((i & 4) ? 0.5 : -0.5) * s);
    }
  }
  return out;
}

/// The largest projected convex-hull area over the headings, pixels².
double largest_silhouette_px2(const std::vector<cv::Point2d>& px) {
  double largest = 0.0;
  std::vector<cv::Point2f> corners(8), hull;
  for (int k = 0; k < kYaws; ++k) {
    for (int i = 0; i < 8; ++i) corners[i] = cv::Point2f(px[static_cast<std::size_t>(8 * k + i)]);
    cv::convexHull(corners, hull);
    largest = std::max(largest, cv::contourArea(hull));
  }
  return largest;
}

}  // namespace

MarkerSizeMap build_marker_size_map(const FloorMapper& mapper, cv::Size image, double marker_size_m,
                                    double centre_height_m, int cell_px) {
  if (!(marker_size_m > 0.0) || cell_px < 1 || image.width < 1 || image.height < 1)
    throw std::invalid_argument("build_marker_size_map: bad marker size, cell or image size");
  const int cols = (image.width + cell_px - 1) / cell_px;
  const int rows = (image.height + cell_px - 1) / cell_px;
  cv::Mat areas(rows, cols, CV_32F, cv::Scalar(0));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const cv::Point2d px((c + 0.5) * cell_px, (r + 0.5) * cell_px);
      const auto at = mapper.pixel_to_floor(px, centre_height_m);
      if (!at) continue;
      // The silhouette changes as the box turns: keep the largest over a quarter turn.
      const cv::Point3d centre(at->x, at->y, centre_height_m);
      areas.at<float>(r, c) = static_cast<float>(largest_silhouette_px2(
          mapper.floor_to_pixels(turned_cube_corners(centre, marker_size_m))));
    }
  }
  return MarkerSizeMap(areas, cell_px);
}

}  // namespace coop::observer
