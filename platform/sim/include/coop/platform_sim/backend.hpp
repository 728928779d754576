// The simulated backend: one robot of a sim::World behind the platform interfaces.
//
// Time is the world's clock (World::time_s, seconds). Nothing here blocks or reads a wall clock.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "coop/platform/robot.hpp"
#include "coop/sim/world.hpp"

namespace coop::platform_sim {

/// Wheels: m/s → nearest libkhepera speed unit (clamped to ±1200, as kh4_set_speed would get
/// it) → back to m/s → World::set_wheel_speeds. The world models the ramp and the drive.
class SimWheels final : public Wheels {
 public:
  SimWheels(sim::World& world, int robot_index) : world_(world), robot_(robot_index) {}
  void set_speeds(double left_mps, double right_mps) override;
  /// The last command in libkhepera units (what the real robot would have been sent).
  int left_units() const { return left_units_; }
  int right_units() const { return right_units_; }

 private:
  sim::World& world_;
  int robot_;
  int left_units_ = 0, right_units_ = 0;
};

/// IR ring: a fresh ray-cast reading from the world (its own seeded noise), stamped with world
/// time.
class SimIrRing final : public IrRing {
 public:
  SimIrRing(sim::World& world, int robot_index) : world_(world), robot_(robot_index) {}
  IrReadings read() override;

 private:
  sim::World& world_;
  int robot_;
};

class SimTopLed final : public TopLed {
 public:
  SimTopLed(sim::World& world, int robot_index) : world_(world), robot_(robot_index) {}
  void set(Rgb8 colour) override;

 private:
  sim::World& world_;
  int robot_;
};

/// Renders one robot's eye frame from a world snapshot into `out` (width, height, rgb).
using EyeRenderFn = std::function<void(const sim::WorldSnapshot&, int robot_index, ImageRgb& out)>;

/// Camera: a new frame is taken when one is due (eye.rate_hz, like the real 16 fps sensor that
/// delivers the latest frame), otherwise the last one is returned. A frame is drawn only when
/// latest() is called: robots that do not look cost nothing. take_due_frame(), called at every
/// control tick just before the robot's controller runs, keeps the world's state of the instant
/// a frame falls due, so a frame read ticks later is the one an eager camera would have drawn
/// at that instant. Without it, latest() takes the due frame itself at the call.
class SimCamera final : public Camera {
 public:
  SimCamera(sim::World& world, int robot_index, double rate_hz, EyeRenderFn render);
  /// Takes the frame due now, if one is (the world's snapshot, not yet drawn).
  void take_due_frame();
  const ImageRgb& latest() override;
  /// Frames taken so far (each one an eager camera would have drawn).
  std::uint32_t frames_taken() const { return taken_; }
  /// Frames drawn so far (read by latest()).
  std::uint32_t frames_drawn() const { return drawn_; }

 private:
  sim::World& world_;
  int robot_;
  double period_s_;
  EyeRenderFn render_;
  ImageRgb frame_;
  double next_due_s_ = 0.0;
  sim::WorldSnapshot due_;  ///< the world when the last frame was taken
  bool due_drawn_ = true;   ///< frame_ holds the last frame taken
  std::uint32_t taken_ = 0;
  std::uint32_t drawn_ = 0;
};

/// The in-process status board for any number of robots: each publishes its flag, each reads
/// everyone else's with the time it was last published (world time).
class StatusBoard {
 public:
  void publish(int robot_id, Status status, int votes, double now_s);
  /// Every robot's latest flag except `robot_id`'s, in order of robot id.
  std::vector<PeerStatus> peers_of(int robot_id) const;

 private:
  std::vector<PeerStatus> entries_;  // sorted by robot_id
};

class SimPeerLink final : public PeerLink {
 public:
  SimPeerLink(StatusBoard& board, const sim::World& world, int robot_id)
      : board_(board), world_(world), id_(robot_id) {}
  void publish(Status own, int votes) override;
  std::vector<PeerStatus> peers() override;

 private:
  StatusBoard& board_;
  const sim::World& world_;
  int id_;
};

/// Everything one simulated robot needs, owned together; `robot()` lends the interfaces.
/// The ObserverFeed and PeerLink are supplied by the caller (in-process board or UDP link),
/// so they may be shared between robots or be network endpoints.
class SimRobot {
 public:
  SimRobot(sim::World& world, int robot_index, EyeRenderFn eye, ObserverFeed* observer,
           PeerLink* peers);
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  Robot& robot() { return robot_; }
  SimWheels& wheels() { return wheels_; }
  SimCamera& camera() { return camera_; }

 private:
  SimWheels wheels_;
  SimIrRing ir_;
  SimCamera camera_;
  SimTopLed led_;
  Robot robot_;
};

}  // namespace coop::platform_sim
