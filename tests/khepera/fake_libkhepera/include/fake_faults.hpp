// Fault injection for the libkhepera test double (tests only). C++14.
//
// Kept apart from fake_control.hpp so that another libkhepera implementation (for example one
// that talks to the simulator) need not carry it. The failures are the real library's:
// kh4_* return +55 (KB_ERROR_KH4RCVERR, I2C read) or +56 (KB_ERROR_KH4SENERR, I2C write), +58
// with a null handle; kh4_init returns -1; kb_camera_init returns -1…-8, -errno, or 1–3 when it
// adjusted the size; kb_frameRead may block for a long time or forever.
//
// The same faults can be set for a whole program through the environment (end-to-end tests):
//   FAKE_LIBKHEPERA_FAULTS="kh4_proximity_ir=55x3,kb_frameRead=hang"
// entries: NAME=CODE (every call), NAME=CODExN (the next N calls), NAME=CODE@K (after K good
// calls), kb_frameRead=hang (forever) or kb_frameRead=hang:MS (each read blocks MS ms).
#pragma once

#include <string>

namespace fake_khepera {

/// The functions the Khepera backend calls.
enum class Fn {
  kh4_init,
  knet_open,  ///< any code makes it return NULL
  kh4_SetSpeedProfile,
  kh4_SetMode,
  kh4_set_speed,
  kh4_proximity_ir,
  kh4_battery_status,
  kh4_SetRGBLeds,
  kb_camera_init,
  kb_captureStart,
  kb_captureStop,
  kb_frameRead,
  kCount
};

/// The real library's codes (kb_error.h, kb_camera.c).
constexpr int kI2cReceiveError = 55;  ///< KB_ERROR_KH4RCVERR
constexpr int kI2cSendError = 56;     ///< KB_ERROR_KH4SENERR
constexpr int kNoHandle = 58;         ///< KB_ERROR_KH4KBNOTINIT
constexpr int kForever = -1;

/// From the call after `after_good_calls` good ones on, `times` calls (kForever: all) of `fn`
/// return `code` without doing their work. kb_camera_init with 1–3 adjusts the size (see
/// Script::camera_width) and is not a failure.
void fail(Fn fn, int code, int times = kForever, int after_good_calls = 0);
/// Each kb_frameRead blocks `block_ms` (kForever: until release_blocked_reads()).
void block_frame_read(long block_ms);
/// Wakes every blocked kb_frameRead and stops blocking new ones.
void release_blocked_reads();
/// kb_frameRead calls blocked right now.
int blocked_reads();
/// No faults, nothing blocked (also done by reset()).
void clear_faults();
/// Parses a FAKE_LIBKHEPERA_FAULTS value; throws std::invalid_argument naming the bad entry.
void apply_fault_spec(const std::string& spec);

}  // namespace fake_khepera
