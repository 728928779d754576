#include "coop/observer/detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace coop::observer {
namespace {

PixelPoint to_pixel_point(const Blob& blob) {
  PixelPoint p;
  p.valid = blob.valid;
  if (blob.valid) {
    p.x_px = blob.centroid_px.x;
    p.y_px = blob.centroid_px.y;
  }
  return p;
}

void check_range(const HsvRange& r, const std::string& name) {
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("observer: colour range '" + name + "': " + what);
  };
  if (r.h_min < 0 || r.h_min > 180 || r.h_max < 0 || r.h_max > 180) bad("hue outside 0-180");
  if (r.s_min < 0 || r.s_max > 255 || r.s_min > r.s_max)
    bad("saturation not 0 <= min <= max <= 255");
  if (r.v_min < 0 || r.v_max > 255 || r.v_min > r.v_max) bad("value not 0 <= min <= max <= 255");
}

bool in_hue(const HsvRange& r, int h) {
  return r.h_min <= r.h_max ? (h >= r.h_min && h <= r.h_max) : (h >= r.h_min || h <= r.h_max);
}

/// Full-resolution window around a blob found on the half-resolution grid: the blob's pixels lie
/// within one pixel of its samples' box; the margin also catches fragments between samples.
cv::Rect fine_window(const cv::Rect& coarse, const cv::Size& full) {
  constexpr int kPad = 4;
  const cv::Rect r(coarse.x * 2 - kPad, coarse.y * 2 - kPad, coarse.width * 2 + 2 * kPad,
                   coarse.height * 2 + 2 * kPad);
  return r & cv::Rect(cv::Point(0, 0), full);
}

/// Unites overlapping windows so no pixel is measured twice.
void unite_overlapping(std::vector<cv::Rect>& rects) {
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i < rects.size() && !changed; ++i) {
      for (std::size_t j = i + 1; j < rects.size(); ++j) {
        if ((rects[i] & rects[j]).area() > 0) {
          rects[i] |= rects[j];
          rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
          changed = true;
          break;
        }
      }
    }
  }
}

/// Mean distance from the centroid along `axis` of the mask's pixels on each side, and their
/// counts: [0] the positive side, [1] the negative one.
void half_means(const cv::Mat& mask, cv::Point2d centroid, cv::Point2d axis,
                std::array<double, 2>& mean, std::array<double, 2>& count) {
  std::array<double, 2> sum{};
  count = {};
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (!row[x]) continue;
      const double t = (x - centroid.x) * axis.x + (y - centroid.y) * axis.y;
      const std::size_t side = t >= 0 ? 0 : 1;
      sum[side] += std::abs(t);
      count[side] += 1;
    }
  }
  for (std::size_t k = 0; k < 2; ++k) mean[k] = count[k] > 0 ? sum[k] / count[k] : 0.0;
}

}  // namespace

double box_gap(const cv::Rect& a, const cv::Rect& b) {
  const double gx = std::max({0, a.x - (b.x + b.width), b.x - (a.x + a.width)});
  const double gy = std::max({0, a.y - (b.y + b.height), b.y - (a.y + a.height)});
  return std::hypot(gx, gy);
}

std::array<Blob, 2> split_blob(const cv::Mat& mask, const Blob& blob, double expected_area_px2) {
  const cv::Moments m = cv::moments(mask, true);
  std::array<Blob, 2> out;
  if (m.m00 <= 0.0) return out;
  const cv::Point2d c(m.m10 / m.m00, m.m01 / m.m00);
  const double phi = 0.5 * std::atan2(2 * m.mu11, m.mu20 - m.mu02);
  const cv::Point2d axis(std::cos(phi), std::sin(phi));
  // Across the axis the blob is one marker wide (variance of a uniform width w: w²/12), so one
  // marker's length along the axis is its expected area over that width.
  const double var_across =
      (axis.y * axis.y * m.mu20 - 2 * axis.x * axis.y * m.mu11 + axis.x * axis.x * m.mu02) / m.m00;
  const double width = std::sqrt(12.0 * std::max(var_across, 1.0));
  const double length = expected_area_px2 / width;
  std::array<double, 2> mean{}, count{};
  half_means(mask, c, axis, mean, count);
  for (std::size_t k = 0; k < 2; ++k) {
    // Two markers of length s at ±h: apart (h ≥ s/2), a half is one marker and its mean is h;
    // overlapping, a half is uniform over [0, h + s/2] and its mean is (h + s/2)/2.
    const double h = mean[k] >= length / 2 ? mean[k] : 2 * mean[k] - length / 2;
    const double sign = k == 0 ? 1.0 : -1.0;
    out[k].valid = true;
    out[k].centroid_px = cv::Point2d(blob.bbox.x, blob.bbox.y) + c + sign * std::max(h, 0.0) * axis;
    out[k].area_px = count[k];
    out[k].bbox = blob.bbox;
  }
  return out;
}

ObserverPoints Detections::points() const {
  ObserverPoints out;
  out.marker_a = to_pixel_point(marker_a);
  out.marker_b = to_pixel_point(marker_b);
  out.goal = to_pixel_point(goal);
  out.robots.reserve(robots.size());
  for (const auto& [id, blob] : robots) out.robots.push_back(RobotPoint{id, to_pixel_point(blob)});
  out.seq = seq;
  out.stamp_s = stamp_s;
  return out;
}

void hsv_mask(const cv::Mat& hsv, const HsvRange& r, cv::Mat& mask, cv::Mat& scratch) {
  if (r.h_min <= r.h_max) {
    cv::inRange(hsv, cv::Scalar(r.h_min, r.s_min, r.v_min), cv::Scalar(r.h_max, r.s_max, r.v_max),
                mask);
    return;
  }
  // Red straddles hue 0: [h_min, 180] ∪ [0, h_max].
  cv::inRange(hsv, cv::Scalar(r.h_min, r.s_min, r.v_min), cv::Scalar(180, r.s_max, r.v_max), mask);
  cv::inRange(hsv, cv::Scalar(0, r.s_min, r.v_min), cv::Scalar(r.h_max, r.s_max, r.v_max), scratch);
  cv::bitwise_or(mask, scratch, mask);
}

Detector::Detector(ObserverConfig config, DetectorOptions options)
    : config_(std::move(config)), options_(options) {
  check_range(config_.red, "red");
  check_range(config_.green, "green");
  for (const auto& [id, range] : config_.robot_colours)
    check_range(range, "robot " + std::to_string(id));
  if (!(config_.min_blob_area_px >= 0.0))
    throw std::invalid_argument("observer: min_blob_area_px must be >= 0");

  classes_ = {config_.red, config_.green};
  for (const auto& rc : config_.robot_colours) classes_.push_back(rc.second);
  groups_.resize((classes_.size() + 7) / 8);
  for (std::size_t k = 0; k < classes_.size(); ++k) {
    ClassGroup& g = groups_[k / 8];
    const auto bit = static_cast<std::uint8_t>(1u << (k % 8));
    const HsvRange& r = classes_[k];
    for (int i = 0; i < 256; ++i) {
      if (in_hue(r, i)) g.h[i] |= bit;
      if (i >= r.s_min && i <= r.s_max) g.s[i] |= bit;
      if (i >= r.v_min && i <= r.v_max) g.v[i] |= bit;
    }
  }
  bits_.resize(groups_.size());
}

void Detector::classify(const cv::Mat& hsv, int group, cv::Mat& bits) const {
  const ClassGroup& g = groups_[static_cast<std::size_t>(group)];
  bits.create(hsv.size(), CV_8UC1);
  for (int y = 0; y < hsv.rows; ++y) {
    const std::uint8_t* p = hsv.ptr<std::uint8_t>(y);
    std::uint8_t* out = bits.ptr<std::uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x, p += 3) out[x] = g.h[p[0]] & g.s[p[1]] & g.v[p[2]];
  }
}

void Detector::classify_bgr(const cv::Mat& bgr, std::vector<cv::Mat>& bits) const {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  bits.resize(groups_.size());
  for (std::size_t g = 0; g < groups_.size(); ++g) classify(hsv, static_cast<int>(g), bits[g]);
}

void Detector::add_fragments(const cv::Mat& mask, cv::Point offset, std::vector<Fragment>& out) {
  contours_.clear();
  cv::findContours(mask, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, offset);
  // A split marker's pieces are kept down to a quarter of the minimum area, for merging.
  const double min_frag = 0.25 * config_.min_blob_area_px;
  for (const auto& c : contours_) {
    const cv::Moments m = cv::moments(c);
    const double area = std::abs(m.m00);
    if (area <= 0.0 || area < min_frag) continue;
    const double sign = m.m00 < 0 ? -1.0 : 1.0;
    out.push_back(Fragment{area, sign * m.m10, sign * m.m01, cv::boundingRect(c)});
  }
}

std::vector<Detector::Fragment> Detector::fragments_of(FrameSource& source, int cls) {
  const int group = cls / 8;
  const cv::Scalar bit(1 << (cls % 8));
  std::vector<Fragment> frags;
  const cv::Rect extent = extents_[static_cast<std::size_t>(cls)];
  if (extent.empty()) return frags;
  // Outside the extent the class's bits are zero: the contours there are the whole image's.
  cv::bitwise_and(bits_[static_cast<std::size_t>(group)](extent), bit, mask_);
  if (!coarse_) {
    add_fragments(mask_, extent.tl(), frags);
    return frags;
  }
  contours_.clear();
  cv::findContours(mask_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, extent.tl());
  std::vector<cv::Rect> windows;
  for (const auto& c : contours_) {
    const cv::Rect r = cv::boundingRect(c);
    if (r.area() < 2) continue;  // one sample: under ~4 px², far below any fragment kept
    windows.push_back(fine_window(r, source.size()));
  }
  unite_overlapping(windows);
  for (const cv::Rect& w : windows) {
    source.region(w, roi_bgr_);
    cv::cvtColor(roi_bgr_, roi_hsv_, cv::COLOR_BGR2HSV);
    classify(roi_hsv_, group, roi_bits_);
    cv::bitwise_and(roi_bits_, bit, roi_bits_);
    add_fragments(roi_bits_, w.tl(), frags);
  }
  return frags;
}

std::vector<Blob> Detector::merge(std::vector<Fragment> frags) const {
  std::sort(frags.begin(), frags.end(),
            [](const Fragment& a, const Fragment& b) { return a.m00 > b.m00; });
  // Greedy, largest first: each fragment joins the first blob whose box is near enough
  // relative to that blob's largest (first) fragment.
  struct Merged {
    Fragment sum;
    double largest;
  };
  std::vector<Merged> merged;
  for (const Fragment& f : frags) {
    Merged* home = nullptr;
    for (Merged& m : merged) {
      if (box_gap(m.sum.bbox, f.bbox) <= options_.merge_gap_frac * std::sqrt(m.largest)) {
        home = &m;
        break;
      }
    }
    if (home == nullptr) {
      merged.push_back(Merged{f, f.m00});
      continue;
    }
    home->sum.m00 += f.m00;
    home->sum.m10 += f.m10;
    home->sum.m01 += f.m01;
    home->sum.bbox |= f.bbox;
  }
  std::vector<Blob> out;
  for (const Merged& m : merged) {
    if (m.sum.m00 < config_.min_blob_area_px) continue;
    out.push_back(Blob{true, cv::Point2d(m.sum.m10 / m.sum.m00, m.sum.m01 / m.sum.m00), m.sum.m00,
                       m.sum.bbox});
  }
  std::sort(out.begin(), out.end(),
            [](const Blob& a, const Blob& b) { return a.area_px > b.area_px; });
  return out;
}

void Detector::split_merged(FrameSource& source, std::vector<Blob>& red, bool& split) {
  split = false;
  if (red.empty() || sizes_.empty()) return;
  const Blob& big = red.front();  // sorted by area: only the largest can hold two markers
  const double expected = sizes_.area_at(big.centroid_px);
  if (!(expected > 0.0) || big.area_px < options_.split_area_factor * expected) return;
  source.region(big.bbox, roi_bgr_);
  cv::cvtColor(roi_bgr_, roi_hsv_, cv::COLOR_BGR2HSV);
  classify(roi_hsv_, 0, roi_bits_);
  cv::bitwise_and(roi_bits_, cv::Scalar(1), roi_bits_);
  const std::array<Blob, 2> halves = split_blob(roi_bits_, big, expected);
  if (!halves[0].valid || !halves[1].valid) return;
  red.erase(red.begin());
  red.insert(red.begin(), halves.begin(), halves.end());
  split = true;
}

void MarkerLabels::label(const std::vector<Blob>& red, Blob& marker_a, Blob& marker_b) {
  const std::size_t n = std::min<std::size_t>(red.size(), 2);
  std::array<Blob, 2> m{};
  for (std::size_t i = 0; i < n; ++i) m[i] = red[i];
  auto cost = [&](const Blob& blob, std::size_t label) {
    return seen_[label] ? cv::norm(blob.centroid_px - last_px_[label]) : 0.0;
  };
  bool swap = false;
  if (n == 2 && seen_[0] && seen_[1]) {
    swap = cost(m[0], 1) + cost(m[1], 0) < cost(m[0], 0) + cost(m[1], 1);
  } else if (n == 2) {
    swap = m[1].centroid_px.x < m[0].centroid_px.x ||
           (m[1].centroid_px.x == m[0].centroid_px.x && m[1].centroid_px.y < m[0].centroid_px.y);
  } else if (n == 1 && seen_[0] && seen_[1]) {
    swap = cost(m[0], 1) < cost(m[0], 0);  // the one marker seen is the nearer of the two
  }
  if (swap) std::swap(m[0], m[1]);
  marker_a = m[0];
  marker_b = m[1];
  for (std::size_t k = 0; k < 2; ++k) {
    if (!m[k].valid) continue;
    seen_[k] = true;
    last_px_[k] = m[k].centroid_px;
  }
}

void MatFrameSource::half(cv::Mat& out) {
  cv::resize(bgr_, out, cv::Size(), 0.5, 0.5, cv::INTER_NEAREST);  // every 2nd pixel
}

Detections Detector::detect(const cv::Mat& bgr, std::uint32_t seq, double stamp_s) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument("observer: detect() needs a non-empty 8-bit BGR image");
  MatFrameSource source(bgr);
  return detect(source, seq, stamp_s);
}

Detections Detector::detect(FrameSource& source, std::uint32_t seq, double stamp_s) {
  const cv::Size size = source.size();
  coarse_ = options_.coarse_to_fine && size.width >= 32 && size.height >= 32;
  if (!coarse_ || !source.half_classes(*this, bits_, extents_)) {
    if (coarse_)
      source.half(small_);
    else
      source.region(cv::Rect(cv::Point(0, 0), size), small_);
    cv::cvtColor(small_, hsv_, cv::COLOR_BGR2HSV);
    for (std::size_t g = 0; g < groups_.size(); ++g) classify(hsv_, static_cast<int>(g), bits_[g]);
    extents_.assign(classes_.size(), cv::Rect(cv::Point(0, 0), hsv_.size()));
  }

  Detections d;
  d.seq = seq;
  d.stamp_s = stamp_s;

  std::vector<Blob> red = merge(fragments_of(source, 0));
  d.red_candidates = static_cast<int>(red.size());
  split_merged(source, red, d.split);
  labels_.label(red, d.marker_a, d.marker_b);

  std::vector<Blob> green = merge(fragments_of(source, 1));
  if (!green.empty()) d.goal = green[0];

  d.robots.reserve(config_.robot_colours.size());
  for (std::size_t i = 0; i < config_.robot_colours.size(); ++i) {
    std::vector<Blob> blobs = merge(fragments_of(source, static_cast<int>(i) + 2));
    d.robots.emplace_back(config_.robot_colours[i].first, blobs.empty() ? Blob{} : blobs[0]);
  }
  return d;
}

NoisyClasses::NoisyClasses(const Detector& detector, int up, int down)
    : detector_(&detector), up_(up), down_(down) {
  for (const HsvRange& r : detector.classes()) {
    Class c;
    c.range = r;
    for (int h = 0; h <= 180; ++h) c.hues_below[h + 1] = c.hues_below[h] + (in_hue(r, h) ? 1 : 0);
    classes_.push_back(c);
  }
}

bool NoisyClasses::any_hue(const Class& c, int h_lo, int h_hi) const {
  // [h_lo, h_hi] may reach below 0 (red wraps to 180 - k) but never past 180 + 180.
  if (h_lo < 0) return any_hue(c, 0, h_hi) || any_hue(c, std::max(0, h_lo + 180), 180);
  h_lo = std::max(0, h_lo);
  h_hi = std::min(180, h_hi);
  return h_lo <= h_hi && c.hues_below[h_hi + 1] - c.hues_below[h_lo] > 0;
}

void NoisyClasses::use_draws(std::vector<cv::Vec3s> draws) {
  auto norm2 = [](const cv::Vec3s& t) { return t[0] * t[0] + t[1] * t[1] + t[2] * t[2]; };
  std::stable_sort(draws.begin(), draws.end(), [&norm2](const cv::Vec3s& a, const cv::Vec3s& b) {
    return norm2(a) < norm2(b);
  });
  draws_ = std::move(draws);
  exact_.clear();
  recent_.clear();
}

bool NoisyClasses::may_be_classified(const std::uint8_t* bgr) const {
  const int colour = bgr[0] | bgr[1] << 8 | bgr[2] << 16;
  constexpr std::size_t kRecent = 1 << 14;
  if (recent_.empty()) recent_.assign(kRecent, -1);
  std::int32_t& slot = recent_[(static_cast<std::uint32_t>(colour) * 2654435761u >> 18) % kRecent];
  if (slot >= 0 && (slot & 0xffffff) == colour) return (slot >> 24) != 0;
  bool answer = bound(bgr);
  if (answer && !draws_.empty()) {
    const auto found = exact_.find(colour);
    if (found != exact_.end()) {
      answer = found->second;
    } else {
      answer = reached(bgr);
      exact_.emplace(colour, answer);
    }
  }
  slot = colour | (answer ? 1 << 24 : 0);
  return answer;
}

bool NoisyClasses::reached(const std::uint8_t* bgr) const {
  // In blocks, smallest draws first: a colour that is in a class already stops early.
  constexpr std::size_t kBlock = 512;
  for (std::size_t first = 0; first < draws_.size(); first += kBlock) {
    const std::size_t n = std::min(kBlock, draws_.size() - first);
    noisy_.create(1, static_cast<int>(n), CV_8UC3);
    std::uint8_t* d = noisy_.ptr<std::uint8_t>(0);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k, ++d)
        *d = static_cast<std::uint8_t>(std::clamp(bgr[k] + draws_[first + i][k], 0, 255));
    detector_->classify_bgr(noisy_, bits_);
    for (const cv::Mat& b : bits_)
      if (cv::countNonZero(b) > 0) return true;
  }
  return false;
}

bool NoisyClasses::bound(const std::uint8_t* bgr) const {
  // Each channel's range under the noise, RGB order.
  std::array<int, 3> lo{}, hi{};
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::max(0, bgr[2 - k] - down_);
    hi[k] = std::min(255, bgr[2 - k] + up_);
  }
  // V is the largest channel; S = 255 (V - smallest) / V, which OpenCV rounds through a
  // fixed-point table to within 0.53: one level of slack either way.
  const int v_lo = std::max({lo[0], lo[1], lo[2]}), v_hi = std::max({hi[0], hi[1], hi[2]});
  const int min_lo = std::min({lo[0], lo[1], lo[2]}), min_hi = std::min({hi[0], hi[1], hi[2]});
  const int diff_lo = std::max(0, v_lo - min_hi), diff_hi = v_hi - min_lo;
  const int s_hi = v_lo == 0 ? 255 : std::min(255, 255 * diff_hi / v_lo + 1);
  const int s_lo = v_hi == 0 ? 0 : std::max(0, 255 * diff_lo / v_hi - 1);
  // H per possible largest channel m (OpenCV: base 0 / 60 / 120 for R / G / B, plus
  // 30 (a - b) / diff with (a, b) = (G, B), (B, R), (R, G)), over the ranges clipped to m being
  // the largest: interval arithmetic on the quotient, one level of slack.
  std::array<int, 3> h_lo{}, h_hi{};
  std::array<bool, 3> possible{};
  bool any_grey = false;  // diff may be 0: OpenCV's hue is then 0, and the bound says nothing
  for (int m = 0; m < 3; ++m) {
    const int a = (m + 1) % 3, b = (m + 2) % 3;
    const int m_lo = std::max({lo[m], lo[a], lo[b]}), m_hi = hi[m];
    if (m_lo > m_hi) continue;  // m can never be the largest
    possible[m] = true;
    const int a_hi = std::min(hi[a], m_hi), b_hi = std::min(hi[b], m_hi);
    const int d_lo = m_lo - std::min(a_hi, b_hi), d_hi = m_hi - std::min(lo[a], lo[b]);
    if (d_lo <= 0) {
      any_grey = true;
      continue;
    }
    const int n_lo = lo[a] - b_hi, n_hi = a_hi - lo[b];
    const double q_lo =
        std::min(static_cast<double>(n_lo) / d_lo, static_cast<double>(n_lo) / d_hi);
    const double q_hi =
        std::max(static_cast<double>(n_hi) / d_lo, static_cast<double>(n_hi) / d_hi);
    h_lo[m] = 60 * m + static_cast<int>(std::floor(30.0 * std::max(-1.0, q_lo))) - 1;
    h_hi[m] = 60 * m + static_cast<int>(std::ceil(30.0 * std::min(1.0, q_hi))) + 1;
  }
  for (const Class& c : classes_) {
    const HsvRange& r = c.range;
    if (v_hi < r.v_min || v_lo > r.v_max || s_hi < r.s_min || s_lo > r.s_max) continue;
    if (any_grey) return true;
    for (int m = 0; m < 3; ++m)
      if (possible[m] && any_hue(c, h_lo[m], h_hi[m])) return true;
  }
  return false;
}

}  // namespace coop::observer
