// The contract between behaviours and a robot, simulated or real. C++14.
//
// Behaviours see only these interfaces. They are ticked with the time passed in, never read a
// clock, never block: every call here returns at once with the latest value the backend has.
#pragma once

#include <vector>

#include "coop/platform/types.hpp"

namespace coop {

/// Differential drive. Speeds in metres per second at the wheel rim; the backend converts to
/// its own units (libkhepera speed units) and applies the speed-profile ramp.
class Wheels {
 public:
  virtual ~Wheels() = default;
  virtual void set_speeds(double left_mps, double right_mps) = 0;
};

/// The IR proximity ring (see IrReadings for the indices and scale).
class IrRing {
 public:
  virtual ~IrRing() = default;
  virtual IrReadings read() = 0;
};

/// The front camera (Khepera IV: 192×144 RGB24, 25 mm above the floor).
class Camera {
 public:
  virtual ~Camera() = default;
  /// The latest frame; valid until the next call.
  virtual const ImageRgb& latest() = 0;
};

/// The top RGB LEDs, used as the marker the Observer tracks.
class TopLed {
 public:
  virtual ~TopLed() = default;
  virtual void set(Rgb8 colour) = 0;
};

/// The latest Observer points (an overwrite board: latest value wins).
class ObserverFeed {
 public:
  virtual ~ObserverFeed() = default;
  virtual ObserverPoints latest() = 0;
};

/// Our status flag and those of any number of peers. `votes` is our push vote (the WAITING
/// robots we count, ourselves included; 0 when not WAITING), see PeerStatus::votes.
class PeerLink {
 public:
  virtual ~PeerLink() = default;
  virtual void publish(Status own, int votes) = 0;
  virtual std::vector<PeerStatus> peers() = 0;
};

/// One robot's devices, borrowed by the behaviours for a tick.
struct Robot {
  int id = 0;
  Wheels* wheels = nullptr;
  IrRing* ir = nullptr;
  Camera* camera = nullptr;
  TopLed* led = nullptr;
  ObserverFeed* observer = nullptr;
  PeerLink* peers = nullptr;
};

}  // namespace coop
