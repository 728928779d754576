// Internal: which pixels of the overhead pinhole view can differ from the previous frame. The
// floor, walls, decals and goal stand still within a trial; only the box and the robots move, so
// a frame needs to redraw only the screen rectangles they covered then and cover now.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "gl.hpp"

namespace coop::sim::render {

/// An axis-aligned box in an object frame, metres.
struct Bounds3 {
  double lo[3] = {0.0, 0.0, 0.0};
  double hi[3] = {0.0, 0.0, 0.0};
  bool empty = true;
  void add(const std::vector<Vertex>& vertices);
};

/// The pixel rectangle (rows top first, as the renderer's targets) that holds every pixel centre
/// an object inside `bounds` (object frame, placed by `model`) can cover under `view_proj`,
/// padded by `pad_px` and cut to `image`. The whole image when part of the box is not in front
/// of the camera by `near_m` (it may be clipped); empty when it is wholly outside the image.
cv::Rect screen_rect(const cv::Matx44d& view_proj, const cv::Matx44d& model, const Bounds3& bounds,
                     double near_m, cv::Size image, int pad_px);

/// Merges overlapping rectangles, and ones whose common bounding rectangle adds fewer than
/// `pass_cost_px` pixels to their two areas (a separate pass costs about that much); drops
/// empty ones. The union of the result covers the union of the input.
std::vector<cv::Rect> merge_rects(std::vector<cv::Rect> rects, double pass_cost_px);

/// Sum of the areas, pixels.
double total_area(const std::vector<cv::Rect>& rects);

}  // namespace coop::sim::render
