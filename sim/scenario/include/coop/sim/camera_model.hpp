// The overhead camera's geometry as the scenario loader checks it: a pinhole with the OpenCV
// lens model, posed by position + look-at. The camera frame is OpenCV's (x right, y down,
// z forward); world +z projects upwards in the image (no roll). Looking straight down, image
// up is world +y. Plain C++ (no OpenCV), so the loader stays light; the renderer may use it to
// stay consistent with the checks.
#pragma once

#include <array>
#include <optional>

#include "coop/sim/scenario.hpp"

namespace coop::sim {

/// fx, fy, cx, cy in pixels: as given, or from the horizontal FOV (square pixels, principal
/// point at ((width − 1)/2, (height − 1)/2), like sim/render) when fx_px is 0.
struct PinholeIntrinsics {
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
};
PinholeIntrinsics resolve_intrinsics(const Intrinsics& intrinsics);

/// World → camera rotation, row-major; rows are the camera's x (right), y (down), z (forward)
/// axes in world coordinates.
std::array<double, 9> camera_rotation(const Vec3& position, const Vec3& look_at);

/// OpenCV's distortion of a normalised image point (x/z, y/z).
std::array<double, 2> distort(const Distortion& d, double x, double y);

/// The largest undistorted normalised radius up to which the radial factor
/// r(1 + k1 r² + k2 r⁴ + k3 r⁶) is strictly increasing, searched up to `r_limit` (returned if
/// it never stops increasing before).
double radial_monotonic_limit(const Distortion& d, double r_limit);

/// Projects world points into the distorted image; set up once per camera.
class CameraProjector {
 public:
  explicit CameraProjector(const OverheadCameraConfig& camera);
  /// Pixel of a world point; nullopt if it is behind the camera or beyond the radius where the
  /// lens model stops being monotonic (there it would fold far points back into the image).
  std::optional<std::array<double, 2>> project(const Vec3& world) const;

 private:
  Vec3 position_;
  std::array<double, 9> rotation_;
  PinholeIntrinsics k_;
  Distortion distortion_;
  double max_radius_;
};

/// One-off convenience for CameraProjector(camera).project(world).
std::optional<std::array<double, 2>> project_to_image(const OverheadCameraConfig& camera,
                                                      const Vec3& world);

/// True if a projected point lies inside the image.
bool inside_image(const Intrinsics& intrinsics, const std::array<double, 2>& pixel);

}  // namespace coop::sim
