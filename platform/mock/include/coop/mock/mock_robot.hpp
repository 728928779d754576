// A mock robot behind the platform interfaces: sensors are scripted by the test, commands are
// recorded and mirrored into readable state (as ros2_control's mock components). C++14.
//
// Optionally the mock integrates a kinematic unicycle from the wheel commands and reports the
// robot's top marker to the Observer feed, so SEARCH can be tested without a physics engine.
#pragma once

#include <vector>

#include "coop/platform/robot.hpp"

namespace coop {
namespace mock {

struct WheelCommand {
  double left_mps = 0.0;
  double right_mps = 0.0;
};

/// A kinematic robot on the floor, seen by an ideal overhead camera.
struct Kinematics {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;  ///< floor pose, θ CCW from +x
  double wheel_base_m = 0.1054;
  double px_per_m = 300.0;
  double origin_x_px = 0.0, origin_y_px = 1080.0;  ///< image point of the floor origin
  /// false: image y = origin − y·scale (an unmirrored view from above); true: mirrored.
  bool mirrored = false;

  PixelPoint pixel() const;
  void advance(const WheelCommand& command, double dt_s);
};

class MockRobot {
 public:
  explicit MockRobot(int id = 1);
  MockRobot(const MockRobot&) = delete;
  MockRobot& operator=(const MockRobot&) = delete;

  /// The device bundle a Controller ticks with. Points into this object.
  Robot robot();
  int id() const { return id_; }

  // Scripted sensors: set them, the devices return them.
  void set_ir(int index, int value);
  /// Front-left, front, front-right; every other sensor reads `floor`.
  void set_front_ir(int front_left, int front, int front_right, int floor = 100);
  IrReadings& ir() { return ir_; }
  /// Replaces the eye's frame; its seq is bumped so the consumer sees a new frame.
  void set_frame(const ImageRgb& frame);
  /// Replaces the Observer's points (the robot marker from kinematics, if on, is kept).
  void set_observer(const ObserverPoints& points);
  ObserverPoints& observer() { return observer_; }
  /// A peer's flag and push vote (PeerStatus::votes) as last heard at stamp_s.
  void set_peer(int robot_id, Status status, double stamp_s, int votes = 0);
  void clear_peers() { peers_.clear(); }
  /// Stamps every peer's flag `now_s`: live peers repeat their flags.
  void refresh_peers(double now_s) {
    for (PeerStatus& p : peers_) p.stamp_s = now_s;
  }

  // Kinematics (off until enabled).
  void enable_kinematics(const Kinematics& start);
  const Kinematics& kinematics() const { return kinematics_; }
  /// Moves the robot by the last wheel command for dt_s and republishes its marker with a new
  /// Observer seq and stamp now_s.
  void advance(double dt_s, double now_s);

  // Recorded commands, mirrored.
  const std::vector<WheelCommand>& wheel_log() const { return wheel_log_; }
  WheelCommand wheels() const;  ///< the last command (zero before the first)
  const std::vector<Status>& published() const { return published_; }
  Status last_status() const;                     ///< last published (INACTIVE before the first)
  int last_votes() const { return last_votes_; }  ///< the vote last published (0 before)
  Rgb8 led() const { return led_; }
  /// Camera::latest() calls so far.
  int camera_reads() const { return camera_reads_; }

 private:
  struct WheelsImpl : Wheels {
    MockRobot* owner;
    void set_speeds(double left_mps, double right_mps) override;
  };
  struct IrImpl : IrRing {
    MockRobot* owner;
    IrReadings read() override;
  };
  struct CameraImpl : Camera {
    MockRobot* owner;
    const ImageRgb& latest() override;
  };
  struct LedImpl : TopLed {
    MockRobot* owner;
    void set(Rgb8 colour) override;
  };
  struct ObserverImpl : ObserverFeed {
    MockRobot* owner;
    ObserverPoints latest() override;
  };
  struct PeersImpl : PeerLink {
    MockRobot* owner;
    void publish(Status own, int votes) override;
    std::vector<PeerStatus> peers() override;
  };

  void put_marker();

  int id_;
  IrReadings ir_;
  ImageRgb frame_;
  ObserverPoints observer_;
  std::vector<PeerStatus> peers_;
  bool kinematic_ = false;
  Kinematics kinematics_;
  std::vector<WheelCommand> wheel_log_;
  std::vector<Status> published_;
  int last_votes_ = 0;
  int camera_reads_ = 0;
  Rgb8 led_;
  WheelsImpl wheels_impl_;
  IrImpl ir_impl_;
  CameraImpl camera_impl_;
  LedImpl led_impl_;
  ObserverImpl observer_impl_;
  PeersImpl peers_impl_;
};

/// Copies each robot's last published status into the other's peer list (a perfect link).
void link_peers(MockRobot& a, MockRobot& b, double now_s);

/// A frame of one colour.
ImageRgb solid_frame(int width_px, int height_px, Rgb8 colour);
/// Paints the rectangle [x0, x1) × [y0, y1), clipped to the frame.
void fill_rect(ImageRgb& frame, int x0, int y0, int x1, int y1, Rgb8 colour);

/// Observer points with markers A, B and the goal valid at the given pixels.
ObserverPoints make_points(double ax_px, double ay_px, double bx_px, double by_px, double goal_x_px,
                           double goal_y_px, std::uint32_t seq, double stamp_s);

}  // namespace mock
}  // namespace coop
