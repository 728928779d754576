#include "regions.hpp"

#include <algorithm>
#include <cmath>

namespace coop::sim::projected {

Moments& Moments::operator+=(const Moments& o) {
  m00 += o.m00;
  m10 += o.m10;
  m01 += o.m01;
  return *this;
}

Moments& Moments::operator-=(const Moments& o) {
  m00 -= o.m00;
  m10 -= o.m10;
  m01 -= o.m01;
  return *this;
}

Moments moments_of(const Polygon& p) {
  Moments m;
  const std::size_t n = p.size();
  if (n < 3) return m;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2d& a = p[i];
    const cv::Point2d& b = p[(i + 1) % n];
    const double cross = a.x * b.y - b.x * a.y;
    m.m00 += cross;
    m.m10 += (a.x + b.x) * cross;
    m.m01 += (a.y + b.y) * cross;
  }
  m.m00 *= 0.5;
  m.m10 /= 6.0;
  m.m01 /= 6.0;
  if (m.m00 < 0) m = Moments{-m.m00, -m.m10, -m.m01};
  return m;
}

double perimeter_of(const Polygon& p) {
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) sum += cv::norm(p[(i + 1) % p.size()] - p[i]);
  return sum;
}

Polygon clip_convex(const Polygon& subject, const Polygon& clip) {
  if (subject.size() < 3 || clip.size() < 3) return {};
  double orient = 0;
  for (std::size_t i = 0; i < clip.size(); ++i) {
    const cv::Point2d& a = clip[i];
    const cv::Point2d& b = clip[(i + 1) % clip.size()];
    orient += a.x * b.y - b.x * a.y;
  }
  const double sign = orient >= 0 ? 1.0 : -1.0;
  Polygon out = subject, in;
  for (std::size_t i = 0; i < clip.size() && !out.empty(); ++i) {
    const cv::Point2d c1 = clip[i], c2 = clip[(i + 1) % clip.size()], e = c2 - c1;
    auto side = [&](const cv::Point2d& p) {
      return sign * (e.x * (p.y - c1.y) - e.y * (p.x - c1.x));
    };
    in.swap(out);
    out.clear();
    for (std::size_t k = 0; k < in.size(); ++k) {
      const cv::Point2d& p = in[k];
      const cv::Point2d& q = in[(k + 1) % in.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
  }
  return out.size() >= 3 ? out : Polygon{};
}

namespace {

double cross(const cv::Point2d& o, const cv::Point2d& a, const cv::Point2d& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// Andrew's monotone chain.
Polygon convex_hull(Polygon pts) {
  if (pts.size() < 3) return pts;
  std::sort(pts.begin(), pts.end(), [](const cv::Point2d& a, const cv::Point2d& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  Polygon h(2 * pts.size());
  std::size_t k = 0;
  for (const cv::Point2d& p : pts) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

cv::Rect2d bounds(const Polygon& p) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const cv::Point2d& q : p) {
    x0 = std::min(x0, q.x);
    y0 = std::min(y0, q.y);
    x1 = std::max(x1, q.x);
    y1 = std::max(y1, q.y);
  }
  return p.empty() ? cv::Rect2d() : cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
}

bool overlap(const cv::Rect2d& a, const cv::Rect2d& b) {
  return a.x <= b.x + b.width && b.x <= a.x + a.width && a.y <= b.y + b.height &&
         b.y <= a.y + a.height;
}

/// A camera-frame polygon clipped to a · p + b ≥ 0.
std::vector<cv::Vec3d> clip_plane(const std::vector<cv::Vec3d>& in, const cv::Vec3d& a, double b) {
  std::vector<cv::Vec3d> out;
  for (std::size_t k = 0; k < in.size(); ++k) {
    const cv::Vec3d& p = in[k];
    const cv::Vec3d& q = in[(k + 1) % in.size()];
    const double sp = a.dot(p) + b, sq = a.dot(q) + b;
    if (sp >= 0) out.push_back(p);
    if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
  }
  return out;
}

/// Clipped at z ≥ near and to the drawn frustum.
std::vector<cv::Vec3d> clip_view(std::vector<cv::Vec3d> pts, const Projector& cam) {
  pts = clip_plane(pts, {0, 0, 1}, -cam.near_m);
  if (cam.tan_x > 0) {
    pts = clip_plane(pts, {-1, 0, cam.tan_x}, 0);
    pts = clip_plane(pts, {1, 0, cam.tan_x}, 0);
    pts = clip_plane(pts, {0, -1, cam.tan_y}, 0);
    pts = clip_plane(pts, {0, 1, cam.tan_y}, 0);
  }
  return pts;
}

/// The image of a camera-frame polygon, each edge followed in `steps` pieces.
Polygon image_of(const std::vector<cv::Vec3d>& cam_pts, const Projector& cam) {
  Polygon out;
  const int steps = std::max(1, cam.edge_steps);
  for (std::size_t k = 0; k < cam_pts.size(); ++k) {
    const cv::Vec3d& p = cam_pts[k];
    const cv::Vec3d& q = cam_pts[(k + 1) % cam_pts.size()];
    for (int j = 0; j < steps; ++j) out.push_back(cam.image(p + (q - p) * (double(j) / steps)));
  }
  return out;
}

/// The silhouette of the part of `solid` in front of the plane (n, d) (n·x > d) and of the near
/// plane: the hull of the images of its corners and edge pieces there.
Polygon silhouette_in_front(const Solid& solid, const cv::Vec3d& n, double d,
                            const Projector& cam) {
  std::vector<cv::Vec3d> world;  // points of the clipped solid's edges
  const int steps = std::max(1, cam.silhouette_steps);
  auto cam_z = [&](const cv::Vec3d& p) { return (cam.R * p + cam.t)[2]; };
  for (const auto& e : solid.edges) {
    cv::Vec3d a = solid.corners[static_cast<std::size_t>(e[0])];
    cv::Vec3d b = solid.corners[static_cast<std::size_t>(e[1])];
    // Clip the edge to both half-spaces: in front of the face's plane and of the near plane.
    bool keep = true;
    for (int plane = 0; plane < 2 && keep; ++plane) {
      const double sa = plane == 0 ? n.dot(a) - d : cam_z(a) - cam.near_m;
      const double sb = plane == 0 ? n.dot(b) - d : cam_z(b) - cam.near_m;
      if (sa <= 0 && sb <= 0) {
        keep = false;
      } else if (sa <= 0) {
        a = a + (b - a) * (sa / (sa - sb));
      } else if (sb <= 0) {
        b = a + (b - a) * (sa / (sa - sb));
      }
    }
    if (!keep) continue;
    for (int j = 0; j <= steps; ++j) world.push_back(a + (b - a) * (double(j) / steps));
  }
  Polygon pts;
  pts.reserve(world.size());
  for (const cv::Vec3d& p : world) pts.push_back(cam.image(cam.R * p + cam.t));
  return convex_hull(std::move(pts));
}

}  // namespace

namespace {

/// False when `other` cannot lie between the camera and the face (spheres around both: the
/// other's must meet the cone from the camera over the face's, and not lie beyond it).
bool may_hide(const Solid& other, const cv::Vec3d& face_centre, double face_radius,
              const cv::Vec3d& eye) {
  const cv::Vec3d axis = face_centre - eye;
  const double length = cv::norm(axis);
  if (length < 1e-9) return true;
  const cv::Vec3d d = axis / length;
  const cv::Vec3d rel = other.centre - eye;
  const double t = rel.dot(d);
  if (t < -other.radius || t - other.radius > length + face_radius) return false;
  const double across = cv::norm(rel - t * d);
  const double cone =
      face_radius * std::max(t + other.radius, 0.0) / std::max(length - face_radius, 1e-6);
  return across <= other.radius + cone + 1e-6;
}

}  // namespace

std::vector<Region> visible_regions(const std::vector<Solid>& solids, const Projector& cam,
                                    unsigned classes) {
  std::vector<Region> out;
  const Polygon frame = {{-0.5, -0.5},
                         {cam.size.width - 0.5, -0.5},
                         {cam.size.width - 0.5, cam.size.height - 0.5},
                         {-0.5, cam.size.height - 0.5}};
  for (std::size_t s = 0; s < solids.size(); ++s) {
    for (const Face& f : solids[s].faces) {
      if (!(classes & (1u << static_cast<unsigned>(f.cls)))) continue;
      if (f.vertices.size() < 3 || f.normal.dot(cam.centre - f.vertices[0]) <= 1e-9) continue;
      std::vector<cv::Vec3d> cam_pts;
      for (const cv::Vec3d& v : f.vertices) cam_pts.push_back(cam.R * v + cam.t);
      cam_pts = clip_view(std::move(cam_pts), cam);
      if (cam_pts.size() < 3) continue;
      Region r;
      r.face = &f;
      r.image = clip_convex(image_of(cam_pts, cam), frame);
      if (r.image.empty()) continue;
      r.visible = moments_of(r.image);
      if (r.visible.m00 <= 0) continue;
      const cv::Rect2d box = bounds(r.image);
      const double d = f.normal.dot(f.vertices[0]);
      cv::Vec3d fc(0, 0, 0);
      for (const cv::Vec3d& v : f.vertices) fc += v;
      fc *= 1.0 / static_cast<double>(f.vertices.size());
      double fr = 0;
      for (const cv::Vec3d& v : f.vertices) fr = std::max(fr, cv::norm(v - fc));
      std::vector<Polygon> hulls;
      for (std::size_t o = 0; o < solids.size(); ++o) {
        if (o == s || !may_hide(solids[o], fc, fr, cam.centre)) continue;
        Polygon hull = silhouette_in_front(solids[o], f.normal, d, cam);
        if (hull.size() < 3 || !overlap(box, bounds(hull))) continue;
        Polygon part = clip_convex(r.image, hull);
        if (part.empty()) continue;
        // Inclusion–exclusion to the second order: two hiders overlapping on one face.
        for (std::size_t j = 0; j < hulls.size(); ++j)
          r.visible += moments_of(clip_convex(r.hidden[j], hull));
        r.visible -= moments_of(part);
        r.hidden.push_back(std::move(part));
        hulls.push_back(std::move(hull));
      }
      if (r.visible.m00 > 1e-9) out.push_back(std::move(r));
    }
  }
  return out;
}

}  // namespace coop::sim::projected
