#include "lens.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace coop::sim::render {
namespace {

struct Coeffs {
  double k1, k2, p1, p2, k3;
};

Coeffs coeffs(const cv::Mat& dist) {
  const auto* d = dist.ptr<double>();
  return {d[0], d[1], d[2], d[3], d[4]};
}

// OpenCV's forward model and its Jacobian.
void distort(const Coeffs& k, double x, double y, double& xd, double& yd, double J[4]) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
  const double dradial_dr2 = k.k1 + r2 * (2.0 * k.k2 + 3.0 * r2 * k.k3);
  xd = x * radial + 2.0 * k.p1 * x * y + k.p2 * (r2 + 2.0 * x * x);
  yd = y * radial + k.p1 * (r2 + 2.0 * y * y) + 2.0 * k.p2 * x * y;
  J[0] = radial + 2.0 * x * x * dradial_dr2 + 2.0 * k.p1 * y + 6.0 * k.p2 * x;
  J[1] = 2.0 * x * y * dradial_dr2 + 2.0 * k.p1 * x + 2.0 * k.p2 * y;
  J[2] = 2.0 * x * y * dradial_dr2 + 2.0 * k.p1 * x + 2.0 * k.p2 * y;
  J[3] = radial + 2.0 * y * y * dradial_dr2 + 6.0 * k.p1 * y + 2.0 * k.p2 * x;
}

}  // namespace

cv::Point2d undistort_normalised(cv::Point2d target, const cv::Mat& dist) {
  return undistort_normalised(target, target, dist);
}

cv::Point2d undistort_normalised(cv::Point2d target, cv::Point2d guess, const cv::Mat& dist) {
  const Coeffs k = coeffs(dist);
  double x = guess.x, y = guess.y;
  for (int i = 0; i < 50; ++i) {
    double xd, yd, J[4];
    distort(k, x, y, xd, yd, J);
    const double ex = xd - target.x, ey = yd - target.y;
    if (ex * ex + ey * ey < 1e-26) break;
    const double det = J[0] * J[3] - J[1] * J[2];
    if (std::abs(det) < 1e-12) break;
    x -= (J[3] * ex - J[1] * ey) / det;
    y -= (J[0] * ey - J[2] * ex) / det;
  }
  return {x, y};
}

LensWarp::LensWarp(const CameraModel& camera)
    : identity_(!camera.has_distortion()), K_(camera.K), size_(camera.width_px, camera.height_px) {
  if (identity_) return;
  const int w = camera.width_px, h = camera.height_px;
  const double fx = camera.K(0, 0), fy = camera.K(1, 1);
  const double cx = camera.K(0, 2), cy = camera.K(1, 2);
  // Exact undistortion on a grid every kStep pixels, bilinear in between: the map is smooth
  // (its second derivative is below 1e-3 px/px² even for strong barrel lenses, so the
  // interpolation error stays under 0.01 px) and this is 64× fewer Newton solves.
  const int gw = (w - 1) / kStep + 2, gh = (h - 1) / kStep + 2;
  cv::Mat gx(gh, gw, CV_64F), gy(gh, gw, CV_64F);
  for (int j = 0; j < gh; ++j) {
    cv::Point2d guess((0 - cx) / fx, (j * kStep - cy) / fy);
    for (int i = 0; i < gw; ++i) {
      const cv::Point2d target((i * kStep - cx) / fx, (j * kStep - cy) / fy);
      guess = undistort_normalised(target, guess, camera.dist);
      gx.at<double>(j, i) = fx * guess.x;
      gy.at<double>(j, i) = fy * guess.y;
    }
  }
  // Undistorted position of every frame pixel, in pixels relative to the principal point, one
  // row at a time: its extremes first, then (the same values again) shifted and converted.
  // Two row buffers instead of two frame-sized float maps and their five whole-frame passes.
  cv::Mat ux(1, w, CV_32F), uy(1, w, CV_32F);
  AlongRows along(w);
  float u_lo = 0.0f, u_hi = 0.0f, v_lo = 0.0f, v_hi = 0.0f;
  for (int v = 0; v < h; ++v) {
    undistorted_row(gx, gy, v, along, ux, uy);
    const auto* px = ux.ptr<float>();
    const auto* py = uy.ptr<float>();
    if (v == 0) u_lo = u_hi = px[0], v_lo = v_hi = py[0];
    for (int u = 0; u < w; ++u) {
      u_lo = std::min(u_lo, px[u]);
      u_hi = std::max(u_hi, px[u]);
      v_lo = std::min(v_lo, py[u]);
      v_hi = std::max(v_hi, py[u]);
    }
  }
  const double u_min = u_lo, u_max = u_hi, v_min = v_lo, v_max = v_hi;
  // Two pixels of margin for bilinear sampling.
  const double pad = 2.0;
  const double new_cx = std::ceil(-u_min + pad), new_cy = std::ceil(-v_min + pad);
  size_ = cv::Size(static_cast<int>(std::ceil(new_cx + u_max + pad)) + 1,
                   static_cast<int>(std::ceil(new_cy + v_max + pad)) + 1);
  if (size_.width > 8192 || size_.height > 8192)
    throw std::invalid_argument("render: lens distortion needs an undistorted view of " +
                                std::to_string(size_.width) + "x" + std::to_string(size_.height) +
                                " px (too strong)");
  // Keep the sub-pixel part of the principal point so the two images agree exactly.
  const double sx = new_cx + (cx - std::floor(cx)), sy = new_cy + (cy - std::floor(cy));
  K_ = cv::Matx33d(fx, 0.0, sx, 0.0, fy, sy, 0.0, 0.0, 1.0);
  map1_.create(h, w, CV_16SC2);
  map2_.create(h, w, CV_16UC1);
  start_tile_taps();
  along.j = -1;
  for (int v = 0; v < h; ++v) {
    undistorted_row(gx, gy, v, along, ux, uy);
    ux += sx;  // float + (float)sx, as on the whole map
    uy += sy;
    cv::Mat m1 = map1_.row(v), m2 = map2_.row(v);
    cv::convertMaps(ux, uy, m1, m2, CV_16SC2);  // writes into the rows: same size and type
    add_tile_taps(v);
  }
}

// Grid row j interpolated along u, for every frame column: (1 − a)·g(j, i) + a·g(j, i + 1).
void LensWarp::grid_row_along(const cv::Mat& g, int j, std::vector<double>& out) {
  const double* r = g.ptr<double>(j);
  for (std::size_t u = 0; u < out.size(); ++u) {
    const int i = static_cast<int>(u) / kStep;
    const double a = static_cast<double>(static_cast<int>(u) - i * kStep) / kStep;
    out[u] = (1 - a) * r[i] + a * r[i + 1];
  }
}

// Frame row v of the bilinear interpolation of the grid (gx, gy), into the 1 × w float rows
// (ux, uy): (1 − b)·top + b·bottom, top and bottom being grid rows j and j + 1 along u.
void LensWarp::undistorted_row(const cv::Mat& gx, const cv::Mat& gy, int v, AlongRows& along,
                               cv::Mat& ux, cv::Mat& uy) {
  const int j = v / kStep;
  if (along.j != j) {
    if (along.j >= 0 && along.j == j - 1) {  // the last bottom row is this top row
      along.top_x.swap(along.bottom_x);
      along.top_y.swap(along.bottom_y);
    } else {
      grid_row_along(gx, j, along.top_x);
      grid_row_along(gy, j, along.top_y);
    }
    along.j = j;
    grid_row_along(gx, j + 1, along.bottom_x);
    grid_row_along(gy, j + 1, along.bottom_y);
  }
  const double b = static_cast<double>(v - j * kStep) / kStep;
  auto* px = ux.ptr<float>();
  auto* py = uy.ptr<float>();
  for (int u = 0; u < ux.cols; ++u) {
    px[u] = static_cast<float>((1 - b) * along.top_x[u] + b * along.bottom_x[u]);
    py[u] = static_cast<float>((1 - b) * along.top_y[u] + b * along.bottom_y[u]);
  }
}

void LensWarp::start_tile_taps() {
  tiles_x_ = (map1_.cols + kTile - 1) / kTile;
  tiles_y_ = (map1_.rows + kTile - 1) / kTile;
  tile_taps_.assign(static_cast<std::size_t>(tiles_x_) * tiles_y_,
                    TapBounds{INT32_MAX, INT32_MAX, INT32_MIN, INT32_MIN});
}

void LensWarp::add_tile_taps(int v) {
  const auto* xy = map1_.ptr<cv::Vec2s>(v);
  TapBounds* t = &tile_taps_[static_cast<std::size_t>(v / kTile) * tiles_x_];
  for (int u0 = 0; u0 < map1_.cols; u0 += kTile, ++t) {
    // A bilinear tap pair starts at the integer part; BORDER_REPLICATE clamps into the image.
    // Clamping is monotone, so the clamped extremes are the extremes clamped.
    const int u1 = std::min(map1_.cols, u0 + kTile);
    int x_lo = xy[u0][0], x_hi = x_lo, y_lo = xy[u0][1], y_hi = y_lo;
    for (int u = u0 + 1; u < u1; ++u) {
      x_lo = std::min<int>(x_lo, xy[u][0]);
      x_hi = std::max<int>(x_hi, xy[u][0]);
      y_lo = std::min<int>(y_lo, xy[u][1]);
      y_hi = std::max<int>(y_hi, xy[u][1]);
    }
    t->x0 = std::min(t->x0, std::clamp(x_lo, 0, size_.width - 1));
    t->y0 = std::min(t->y0, std::clamp(y_lo, 0, size_.height - 1));
    t->x1 = std::max(t->x1, std::clamp(x_hi + 1, 0, size_.width - 1));
    t->y1 = std::max(t->y1, std::clamp(y_hi + 1, 0, size_.height - 1));
  }
}

void LensWarp::apply(const cv::Mat& src, cv::Mat& dst) const {
  cv::remap(src, dst, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

void LensWarp::apply(const cv::Mat& src, cv::Mat& dst, const cv::Rect& frame_rect) const {
  cv::Mat part = dst(frame_rect);  // remap writes in place: same size and type
  cv::remap(src, part, map1_(frame_rect), map2_(frame_rect), cv::INTER_LINEAR,
            cv::BORDER_REPLICATE);
}

cv::Rect LensWarp::affected(const cv::Rect& r) const {
  const int rx1 = r.x + r.width - 1, ry1 = r.y + r.height - 1;
  int x0 = INT32_MAX, y0 = INT32_MAX, x1 = INT32_MIN, y1 = INT32_MIN;
  for (int j = 0; j < tiles_y_; ++j) {
    for (int i = 0; i < tiles_x_; ++i) {
      const TapBounds& t = tile_taps_[static_cast<std::size_t>(j) * tiles_x_ + i];
      if (t.x1 < r.x || t.x0 > rx1 || t.y1 < r.y || t.y0 > ry1) continue;
      x0 = std::min(x0, i);
      y0 = std::min(y0, j);
      x1 = std::max(x1, i);
      y1 = std::max(y1, j);
    }
  }
  if (x0 > x1) return cv::Rect();
  const cv::Rect tiles(x0 * kTile, y0 * kTile, (x1 - x0 + 1) * kTile, (y1 - y0 + 1) * kTile);
  return tiles & cv::Rect(0, 0, map1_.cols, map1_.rows);
}

SensorNoise::SensorNoise(cv::Size frame, double sd, std::uint64_t seed) : rng_(seed) {
  if (!(sd > 0.0)) return;
  const cv::Size size(frame.width + kMargin, frame.height + kMargin);
  const std::uint64_t field_seed = seed ^ 0x9E3779B97F4A7C15ULL;
  // The normals row by row (the generator's draws run on from row to row, so these are the
  // values of one fill of the whole field), rounded into signed bytes.
  cv::RNG rng(field_seed);
  cv::Mat row(1, size.width, CV_32FC3);
  field_.create(size, CV_8SC3);
  double lowest = 0.0, highest = 0.0;
  for (int y = 0; y < size.height; ++y) {
    rng.fill(row, cv::RNG::NORMAL, 0.0, sd);
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(row.reshape(1), &lo, &hi);
    lowest = std::min(lowest, lo);
    highest = std::max(highest, hi);
    if (lowest < -128.0 || highest > 127.0) break;  // does not fit: the two parts below
    cv::Mat out = field_.row(y);
    row.convertTo(out, CV_8SC3);
  }
  if (lowest >= -128.0 && highest <= 127.0) {
    // Rounding is monotone, so the rounded field's extremes are the extremes rounded (as
    // convertTo rounds: to nearest, ties to even); no second pass over the field.
    up_ = std::max(0, cvRound(highest));
    down_ = std::max(0, -cvRound(lowest));
    return;
  }
  field_.release();
  cv::Mat field(size, CV_32FC3);
  cv::RNG(field_seed).fill(field, cv::RNG::NORMAL, 0.0, sd);
  field.convertTo(plus_, CV_8UC3);  // saturates negatives to 0
  cv::Mat negated = -field;
  negated.convertTo(minus_, CV_8UC3);
  double most = 0.0;
  cv::minMaxLoc(plus_.reshape(1), nullptr, &most);
  up_ = static_cast<int>(most);
  cv::minMaxLoc(minus_.reshape(1), nullptr, &most);
  down_ = static_cast<int>(most);
}

std::vector<cv::Vec3s> SensorNoise::draws() const {
  std::vector<cv::Vec3s> out;
  const int span = up_ + down_ + 1;
  if (field_.empty() || span > 64) return out;  // 64³ flags at most
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(span) * span * span, 0);
  for (int y = 0; y < field_.rows; ++y) {
    const std::int8_t* f = field_.ptr<std::int8_t>(y);
    for (int x = 0; x < field_.cols; ++x, f += 3) {
      const std::size_t i =
          (static_cast<std::size_t>(f[0] + down_) * span + (f[1] + down_)) * span + (f[2] + down_);
      if (seen[i]) continue;
      seen[i] = 1;
      out.emplace_back(f[0], f[1], f[2]);
    }
  }
  return out;
}

cv::Rect SensorNoise::next_window(cv::Size frame) {
  std::uniform_int_distribution<int> offset(0, kMargin);
  // Sequenced: as two arguments of one call their order would be up to the compiler.
  const int x = offset(rng_);
  const int y = offset(rng_);
  return cv::Rect(x, y, frame.width, frame.height);
}

// Noise-field bytes (row y, byte x of the field) added to n bytes of s, into d, saturating.
void SensorNoise::add_row(const std::uint8_t* s, int y, int x, int n, std::uint8_t* d) const {
  int i = 0;
  if (!field_.empty()) {
    const std::int8_t* f = field_.ptr<std::int8_t>(y) + x;
#if CV_SIMD
    // s + f clamped to 0 … 255 is (s − 128) + f saturated to −128 … 127, plus 128.
    const cv::v_uint8 flip = cv::vx_setall_u8(0x80);
    for (; i + cv::v_uint8::nlanes <= n; i += cv::v_uint8::nlanes) {
      const cv::v_int8 centred = cv::v_reinterpret_as_s8(cv::vx_load(s + i) ^ flip);
      cv::v_store(d + i, cv::v_reinterpret_as_u8(centred + cv::vx_load(f + i)) ^ flip);
    }
#endif
    for (; i < n; ++i) d[i] = static_cast<std::uint8_t>(std::clamp(s[i] + f[i], 0, 255));
    return;
  }
  const std::uint8_t* p = plus_.ptr<std::uint8_t>(y) + x;
  const std::uint8_t* m = minus_.ptr<std::uint8_t>(y) + x;
#if CV_SIMD
  for (; i + cv::v_uint8::nlanes <= n; i += cv::v_uint8::nlanes)
    cv::v_store(d + i, (cv::vx_load(s + i) + cv::vx_load(p + i)) - cv::vx_load(m + i));
#endif
  for (; i < n; ++i) {
    const int v = std::min(255, s[i] + p[i]) - m[i];
    d[i] = static_cast<std::uint8_t>(std::max(0, v));
  }
}

void SensorNoise::apply(const cv::Mat& src, cv::Mat& dst) {
  const cv::Rect roi = next_window(src.size());
  dst.create(src.size(), src.type());
  // One pass of saturating add then saturating subtract (cv::add then cv::subtract would read
  // and write the frame twice). Each byte is read before it is written: in place is safe.
  const int n = src.cols * src.channels();
  for (int y = 0; y < src.rows; ++y)
    add_row(src.ptr<std::uint8_t>(y), roi.y + y, 3 * roi.x, n, dst.ptr<std::uint8_t>(y));
}

void SensorNoise::apply_region(const cv::Mat& src, const cv::Rect& window, const cv::Rect& r,
                               cv::Mat& dst) const {
  dst.create(r.size(), CV_8UC3);
  for (int y = 0; y < r.height; ++y)
    add_row(src.ptr<std::uint8_t>(r.y + y) + 3 * r.x, window.y + r.y + y, 3 * (window.x + r.x),
            3 * r.width, dst.ptr<std::uint8_t>(y));
}

void SensorNoise::apply_half(const cv::Mat& src, const cv::Rect& window, cv::Mat& dst) const {
  dst.create(cvRound(src.rows * 0.5), cvRound(src.cols * 0.5), CV_8UC3);
  // The whole source row through the vector add, then every second pixel of it: faster than
  // the add on the picked pixels one byte at a time.
  std::vector<std::uint8_t> row(static_cast<std::size_t>(src.cols) * 3);
  for (int y = 0; y < dst.rows; ++y) {
    add_row(src.ptr<std::uint8_t>(2 * y), window.y + 2 * y, 3 * window.x, src.cols * 3, row.data());
    std::uint8_t* d = dst.ptr<std::uint8_t>(y);
    const std::uint8_t* r = row.data();
    for (int x = 0; x < dst.cols; ++x, d += 3, r += 6) {
      d[0] = r[0];
      d[1] = r[1];
      d[2] = r[2];
    }
  }
}

void SensorNoise::apply_half_points(const cv::Mat& src, const cv::Rect& window,
                                    const std::vector<cv::Point>& at, cv::Mat& dst) const {
  dst.create(1, static_cast<int>(at.size()), CV_8UC3);
  std::uint8_t* d = dst.ptr<std::uint8_t>(0);
  if (!field_.empty()) {
    // One pixel's three bytes at a time: the marked samples come in short runs.
    for (const cv::Point& p : at) {
      const int y = 2 * p.y, x = 2 * p.x;
      const std::uint8_t* s = src.ptr<std::uint8_t>(y) + 3 * x;
      const std::int8_t* f = field_.ptr<std::int8_t>(window.y + y) + 3 * (window.x + x);
      for (int k = 0; k < 3; ++k, ++d)
        *d = static_cast<std::uint8_t>(std::clamp(s[k] + f[k], 0, 255));
    }
    return;
  }
  std::vector<std::uint8_t> run;
  // Runs of neighbouring samples in a row through the vector add, as apply_half does.
  for (std::size_t i = 0; i < at.size();) {
    std::size_t j = i + 1;
    while (j < at.size() && at[j].y == at[i].y && at[j].x == at[j - 1].x + 1) ++j;
    const int y = 2 * at[i].y, x = 2 * at[i].x;
    const int n = 6 * static_cast<int>(j - i - 1) + 3;
    run.resize(static_cast<std::size_t>(n));
    add_row(src.ptr<std::uint8_t>(y) + 3 * x, window.y + y, 3 * (window.x + x), n, run.data());
    for (int k = 0; k < n; k += 6, d += 3) {
      d[0] = run[static_cast<std::size_t>(k)];
      d[1] = run[static_cast<std::size_t>(k) + 1];
      d[2] = run[static_cast<std::size_t>(k) + 2];
    }
    i = j;
  }
}

}  // namespace coop::sim::render
