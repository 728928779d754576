// Conversions at the edges: libkhepera speed units, the thesis's inches.
#pragma once

#include <cmath>

namespace coop {

/// One libkhepera speed unit in metres per second (K-Team: 0.678181 mm/s).
constexpr double kKh4SpeedUnitMps = 0.678181e-3;
/// Closed-loop speed limit of the Khepera IV, in libkhepera units (docs/khepera4.md).
constexpr int kKh4MaxSpeedUnits = 1200;
/// The same limit in metres per second: 1200 × 0.678181 mm/s = 0.8138172 m/s.
constexpr double kKh4MaxSpeedMps = kKh4MaxSpeedUnits * kKh4SpeedUnitMps;
/// Encoder pulses per millimetre of wheel travel.
constexpr double kKh4PulsesPerMm = 147.45;

/// Metres per second to the nearest libkhepera speed unit, clamped to the closed-loop range.
inline int kh4_units_from_mps(double mps) {
  const double units = std::round(mps / kKh4SpeedUnitMps);
  if (units > kKh4MaxSpeedUnits) return kKh4MaxSpeedUnits;
  if (units < -kKh4MaxSpeedUnits) return -kKh4MaxSpeedUnits;
  return static_cast<int>(units);
}

inline double mps_from_kh4_units(int units) {
  return units * kKh4SpeedUnitMps;
}

constexpr double kMetresPerInch = 0.0254;
constexpr double kMetresPerFoot = 0.3048;

}  // namespace coop
