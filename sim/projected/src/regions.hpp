// Internal: what a camera sees of the coloured faces of a scene of convex solids, as image
// polygons and their moments, with occlusion by the other solids. No pixels are drawn.
#pragma once

#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/sim/projected/solids.hpp"

namespace coop::sim::projected {

using Polygon = std::vector<cv::Point2d>;

/// Area moments of a region, pixels: m00 = area, (m10, m01) / m00 = centroid.
struct Moments {
  double m00 = 0, m10 = 0, m01 = 0;
  Moments& operator+=(const Moments& o);
  Moments& operator-=(const Moments& o);
};

/// Moments of a simple polygon (either winding).
Moments moments_of(const Polygon& p);
double perimeter_of(const Polygon& p);
/// Sutherland–Hodgman: `subject` (any simple polygon) inside the convex polygon `clip`.
Polygon clip_convex(const Polygon& subject, const Polygon& clip);

/// A camera: world → camera frame (x right, y down, z forward, metres) → image pixels (the
/// centre of the top-left pixel at (0, 0)).
struct Projector {
  cv::Matx33d R;
  cv::Vec3d t;
  cv::Vec3d centre;  ///< the camera's position in the world
  double near_m = 0.01;
  cv::Size size;
  /// Camera frame → pixel for points with z > 0 (the lens included).
  std::function<cv::Point2d(const cv::Vec3d&)> image;
  /// Pieces each projected edge is cut into, so a lens's curved image of it is followed.
  int edge_steps = 1;
  /// The same for the hiding solids' silhouettes (their hull is convex anyway).
  int silhouette_steps = 1;
  /// If > 0: only rays with |x/z| ≤ tan_x and |y/z| ≤ tan_y are drawn (the pinhole a wide lens
  /// is remapped from sees no further).
  double tan_x = 0, tan_y = 0;
};

/// One coloured face as the camera sees it: its image clipped to the frame, and the parts of
/// that image that nearer solids hide.
struct Region {
  const Face* face = nullptr;
  Polygon image;                ///< the face's image inside the frame
  std::vector<Polygon> hidden;  ///< image ∩ each hiding solid's silhouette
  Moments visible;              ///< moments of image minus the hidden parts
};

/// Every coloured face of `solids` that faces the camera and lands in its frame, with
/// occlusion: a solid hides a face where the part of it in front of the face's plane covers it.
/// `classes`: bit k set = faces of FaceClass k are wanted.
std::vector<Region> visible_regions(const std::vector<Solid>& solids, const Projector& cam,
                                    unsigned classes = ~0u);

}  // namespace coop::sim::projected
