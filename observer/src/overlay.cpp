#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "coop/observer/detector.hpp"

namespace coop::observer {
namespace {

const cv::Scalar kMarkerColour(255, 255, 0);  // cyan on red
const cv::Scalar kGoalColour(255, 0, 255);    // magenta on green
const cv::Scalar kRobotColour(0, 255, 255);   // yellow
const cv::Scalar kLineColour(255, 255, 255);

void draw_blob(cv::Mat& img, const Blob& blob, const std::string& label, const cv::Scalar& colour,
               int thick) {
  if (!blob.valid) return;
  const cv::Point c(cvRound(blob.centroid_px.x), cvRound(blob.centroid_px.y));
  cv::rectangle(img, blob.bbox, colour, thick);
  cv::drawMarker(img, c, colour, cv::MARKER_CROSS, 6 * thick + 6, thick);
  cv::putText(img, label, blob.bbox.tl() + cv::Point(0, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4 * thick,
              colour, thick);
}

}  // namespace

cv::Mat draw_overlay(const cv::Mat& bgr, const Detections& d) {
  cv::Mat img = bgr.clone();
  const int thick = std::max(1, img.cols / 640);
  const double scale = 0.5 * thick;

  draw_blob(img, d.marker_a, "A", kMarkerColour, thick);
  draw_blob(img, d.marker_b, "B", kMarkerColour, thick);
  draw_blob(img, d.goal, "goal", kGoalColour, thick);
  for (const auto& [id, blob] : d.robots)
    draw_blob(img, blob, "R" + std::to_string(id), kRobotColour, thick);

  // D1, D2: the goal-to-marker pixel distances the behaviours use.
  std::string text = "#" + std::to_string(d.seq);
  double d1 = NAN, d2 = NAN;
  if (d.goal.valid && d.marker_a.valid) {
    cv::line(img, d.goal.centroid_px, d.marker_a.centroid_px, kLineColour, thick);
    d1 = cv::norm(d.goal.centroid_px - d.marker_a.centroid_px);
  }
  if (d.goal.valid && d.marker_b.valid) {
    cv::line(img, d.goal.centroid_px, d.marker_b.centroid_px, kLineColour, thick);
    d2 = cv::norm(d.goal.centroid_px - d.marker_b.centroid_px);
  }
  char buf[128];
  if (std::isfinite(d1) && std::isfinite(d2)) {
    std::snprintf(buf, sizeof buf, "  D1 %.1f  D2 %.1f  delta %.1f px", d1, d2, std::abs(d1 - d2));
  } else {
    std::snprintf(buf, sizeof buf, "  A %s  B %s  goal %s", d.marker_a.valid ? "ok" : "--",
                  d.marker_b.valid ? "ok" : "--", d.goal.valid ? "ok" : "--");
  }
  text += buf;
  const cv::Point org(10, static_cast<int>(30 * scale) + 10);
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3 * thick);
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, kLineColour, thick);
  return img;
}

}  // namespace coop::observer
