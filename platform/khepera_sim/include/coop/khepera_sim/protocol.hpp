// The wire format between the simulator-libkhepera (inside coop-robot) and the simulator that
// owns the world. C++14.
//
// A Unix stream socket per channel: the robot opens one for the dsPIC (kh4_* calls, I2C on a
// real robot) and one for the camera (kb_frameRead blocks for about three frame periods, and
// must not hold up the control thread's wheel commands). Every request is one fixed-size
// Request; every reply a ReplyHeader and `length` payload bytes. Native byte order and sizes:
// both ends run on one machine (x86-64 host or the same host under qemu-arm, both little-endian,
// int32 everywhere).
#pragma once

#include <cstdint>

namespace coop {
namespace khepera_sim {

/// Environment variables the robot process reads (set by the simulator when it spawns it).
constexpr const char* kSocketEnv = "COOP_SIM_SOCKET";  ///< path of the simulator's socket
constexpr const char* kRobotEnv = "COOP_SIM_ROBOT";    ///< robot index in the scenario (0-based)

enum class Channel : std::int32_t { kDsPic = 0, kCamera = 1 };

enum class Op : std::int32_t {
  kHello = 1,       ///< arg0 robot index, arg1 Channel
  kSetSpeed = 2,    ///< arg0 left, arg1 right, libkhepera speed units
  kSetMode = 3,     ///< arg0 kh4Reg* mode
  kSetProfile = 4,  ///< arg0–4 acc_inc, acc_div, min_speed_acc, min_speed_dec, max_speed
  kSetLeds = 5,     ///< arg0–8 six-bit levels, left RGB, right RGB, back RGB
  kReadIr = 6,      ///< reply: 24 bytes, 12 little-endian uint16 (ring 0–7, ground 8–11)
  kBattery = 7,     ///< reply: 12 bytes of the DS2781 gauge, K-Team's layout
  kCameraInit = 8,  ///< arg0 width, arg1 height; reply: two int32, the size the camera uses
  kCaptureStart = 9,
  kFrameRead = 10,  ///< reply (after about three frame periods): width·height·3 bytes RGB24
  kCaptureStop = 11,
  kCameraRelease = 12,
};

struct Request {
  Op op;
  std::int32_t arg[9];
};
static_assert(sizeof(Request) == 40, "Request must have no padding");

/// `status` is what the library call returns: 0 ok, libkhepera's positive I2C codes, or a
/// negative camera code.
struct ReplyHeader {
  std::int32_t status;
  std::uint32_t length;
};
static_assert(sizeof(ReplyHeader) == 8, "ReplyHeader must have no padding");

/// libkhepera 2.1's I2C error codes (positive, unlike the rest of the library).
constexpr std::int32_t kErrorReceive = 55;   ///< KB_ERROR_KH4RCVERR: kh4_getcommand failed
constexpr std::int32_t kErrorSend = 56;      ///< kh4_sendcommand failed
constexpr std::int32_t kErrorNoDevice = 58;  ///< a null device handle
/// kb_frameRead's "read error" (the real library's select/ioctl failures are −1 … −6).
constexpr std::int32_t kFrameReadError = -1;
/// kb_camera_init: "no /dev/video0" (K-Team's code −1).
constexpr std::int32_t kCameraMissing = -1;

/// Largest payload either side accepts (a 752×480 RGB24 frame).
constexpr std::uint32_t kMaxPayloadBytes = 752u * 480u * 3u;

}  // namespace khepera_sim
}  // namespace coop
