#include "coop/sim/render/eye_lens.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace coop::sim::render {
namespace {

/// Angle off the axis of the ray through image radius r, equisolid lens of focal length f.
double equisolid_theta(double r, double f) {
  return 2.0 * std::asin(std::min(r / (2.0 * f), 1.0));
}

double lens_focal_px(const EyeCameraConfig& eye) {
  return eye.lens == EyeLens::kPinhole ? 0.5 * eye.width_px / std::tan(0.5 * eye.hfov_rad)
                                       : 0.5 * eye.width_px / (2.0 * std::sin(0.25 * eye.hfov_rad));
}

}  // namespace

EyeSource eye_source(const EyeCameraConfig& eye) {
  const double f = lens_focal_px(eye);
  if (eye.lens == EyeLens::kPinhole) return {cv::Size(eye.width_px, eye.height_px), f};
  // The source reaches the middle of each edge (the centre keeps its resolution); the corners
  // lie beyond any sane pinhole.
  const double tx = std::tan(equisolid_theta(0.5 * eye.width_px, f));
  const double ty = std::tan(equisolid_theta(0.5 * eye.height_px, f));
  return {cv::Size(2 * static_cast<int>(std::ceil(f * tx)) + 2,
                   2 * static_cast<int>(std::ceil(f * ty)) + 2),
          f};
}

EyeLensMap::EyeLensMap(const EyeCameraConfig& eye)
    : eye_(eye), f_(lens_focal_px(eye)), source_(eye_source(eye)) {
  if (pinhole()) return;
  cv::Mat mx(eye.height_px, eye.width_px, CV_32F), my(eye.height_px, eye.width_px, CV_32F);
  for (int v = 0; v < eye.height_px; ++v) {
    for (int u = 0; u < eye.width_px; ++u) {
      const cv::Point2d s = source_point(u, v);
      mx.at<float>(v, u) = static_cast<float>(s.x);
      my.at<float>(v, u) = static_cast<float>(s.y);
    }
  }
  cv::convertMaps(mx, my, map1_, map2_, CV_16SC2);
  framed_map1_.create(map1_.size(), map1_.type());
  const int w = source_.size.width, h = source_.size.height;
  for (int v = 0; v < map1_.rows; ++v) {
    const auto* in = map1_.ptr<cv::Vec2s>(v);
    auto* out = framed_map1_.ptr<cv::Vec2s>(v);
    for (int u = 0; u < map1_.cols; ++u) {
      out[u][0] = static_cast<short>(std::clamp<int>(in[u][0], -1, w - 1) + 1);
      out[u][1] = static_cast<short>(std::clamp<int>(in[u][1], -1, h - 1) + 1);
    }
  }
}

void EyeLensMap::apply_framed(const cv::Mat& framed_rgba, cv::Mat& eye_rgba) const {
  cv::remap(framed_rgba, eye_rgba, framed_map1_, map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

void EyeLensMap::replicate_edge(cv::Mat& framed) {
  const int w = framed.cols, h = framed.rows;
  for (int y = 1; y < h - 1; ++y) {
    auto* row = framed.ptr<cv::Vec4b>(y);
    row[0] = row[1];
    row[w - 1] = row[w - 2];
  }
  framed.row(1).copyTo(framed.row(0));
  framed.row(h - 2).copyTo(framed.row(h - 1));
}

void EyeLensMap::apply(const cv::Mat& source_rgba, cv::Mat& eye_rgba) const {
  if (pinhole()) {
    source_rgba.copyTo(eye_rgba);
    return;
  }
  cv::remap(source_rgba, eye_rgba, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

cv::Point2d EyeLensMap::source_point(double u, double v) const {
  if (pinhole()) return {u, v};
  const double cx = 0.5 * (eye_.width_px - 1), cy = 0.5 * (eye_.height_px - 1);
  const double fs = source_.focal_px;
  const double scx = 0.5 * (source_.size.width - 1), scy = 0.5 * (source_.size.height - 1);
  const double dx = u - cx, dy = v - cy, r = std::hypot(dx, dy);
  // tan θ / r: the source's scale along this radius (1/f at the centre).
  const double k = r > 1e-9 ? std::tan(std::min(equisolid_theta(r, f_), 1.55)) / r : 1.0 / f_;
  return {scx + fs * k * dx, scy + fs * k * dy};
}

cv::Point2d EyeLensMap::project(const cv::Vec3d& ray) const {
  const double cx = 0.5 * (eye_.width_px - 1), cy = 0.5 * (eye_.height_px - 1);
  const double side = std::hypot(ray[0], ray[1]);
  if (pinhole()) return {cx + f_ * ray[0] / ray[2], cy + f_ * ray[1] / ray[2]};
  if (side < 1e-12) return {cx, cy};
  const double theta = std::atan2(side, ray[2]);
  const double r = 2.0 * f_ * std::sin(0.5 * theta);
  return {cx + r * ray[0] / side, cy + r * ray[1] / side};
}

}  // namespace coop::sim::render
