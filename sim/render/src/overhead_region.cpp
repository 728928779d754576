#include "overhead_region.hpp"

#include <algorithm>
#include <cmath>

namespace coop::sim::render {

void Bounds3::add(const std::vector<Vertex>& vertices) {
  for (const Vertex& v : vertices) {
    for (int k = 0; k < 3; ++k) {
      if (empty || v.p[k] < lo[k]) lo[k] = v.p[k];
      if (empty || v.p[k] > hi[k]) hi[k] = v.p[k];
    }
    empty = false;
  }
}

cv::Rect screen_rect(const cv::Matx44d& view_proj, const cv::Matx44d& model, const Bounds3& b,
                     double near_m, cv::Size image, int pad_px) {
  const cv::Rect whole(0, 0, image.width, image.height);
  if (b.empty) return cv::Rect();
  const cv::Matx44d mvp = view_proj * model;
  double x_min = HUGE_VAL, x_max = -HUGE_VAL, y_min = HUGE_VAL, y_max = -HUGE_VAL;
  for (int corner = 0; corner < 8; ++corner) {
    const cv::Vec4d p(corner & 1 ? b.hi[0] : b.lo[0], corner & 2 ? b.hi[1] : b.lo[1],
                      corner & 4 ? b.hi[2] : b.lo[2], 1.0);
    const cv::Vec4d c = mvp * p;
    // The projection's w is the camera-frame depth: near it GL clips, and the hull of the
    // projected corners no longer bounds what is drawn.
    if (!(c[3] > near_m)) return whole;
    // Window coordinates: pixel (i, j) is covered when its centre (i + 0.5, j + 0.5) is inside.
    const double x = 0.5 * (c[0] / c[3] + 1.0) * image.width;
    const double y = 0.5 * (c[1] / c[3] + 1.0) * image.height;
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    y_min = std::min(y_min, y);
    y_max = std::max(y_max, y);
  }
  // Far outside the image the int conversion would overflow; anything beyond it is cut anyway.
  const double limit = 4.0 * std::max(image.width, image.height);
  auto cut = [limit](double v) { return std::clamp(v, -limit, limit); };
  const int x0 = static_cast<int>(std::floor(cut(x_min))) - pad_px;
  const int y0 = static_cast<int>(std::floor(cut(y_min))) - pad_px;
  const int x1 = static_cast<int>(std::ceil(cut(x_max))) + pad_px;
  const int y1 = static_cast<int>(std::ceil(cut(y_max))) + pad_px;
  if (x1 <= x0 || y1 <= y0) return cv::Rect();
  return cv::Rect(x0, y0, x1 - x0, y1 - y0) & whole;
}

std::vector<cv::Rect> merge_rects(std::vector<cv::Rect> rects, double pass_cost_px) {
  rects.erase(
      std::remove_if(rects.begin(), rects.end(), [](const cv::Rect& r) { return r.empty(); }),
      rects.end());
  // A handful of rectangles (the box and two robots, now and before): pairwise is plenty.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < rects.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < rects.size() && !merged; ++j) {
        const cv::Rect u = rects[i] | rects[j];
        const double extra = u.area() - rects[i].area() - rects[j].area();
        if ((rects[i] & rects[j]).area() > 0 || extra < pass_cost_px) {
          rects[i] = u;
          rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
      }
    }
  }
  return rects;
}

double total_area(const std::vector<cv::Rect>& rects) {
  double a = 0.0;
  for (const cv::Rect& r : rects) a += r.area();
  return a;
}

}  // namespace coop::sim::render
