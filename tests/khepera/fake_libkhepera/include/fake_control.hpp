// Control and inspection of the libkhepera test double (tests only). C++14.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace fake_khepera {

/// What the robot "senses". Reset by reset(). Failures: fake_faults.hpp.
struct Script {
  std::array<unsigned char, 24> ir{};  ///< the 24 bytes kh4_proximity_ir writes
  unsigned camera_width = 192;         ///< size kb_camera_init reports back when it adjusts (1–3)
  unsigned camera_height = 144;
  std::array<unsigned char, 12> battery{};  ///< the bytes kh4_battery_status writes
  int frame_sleep_us = 2000;                ///< kb_frameRead "exposure" time
};

/// Forget every call, restore the default script, clear the faults.
void reset();
/// The script (edit before the code under test runs).
Script& script();
/// Every call so far (also appended to the file named by $FAKE_LIBKHEPERA_LOG, if set, for
/// end-to-end tests of a whole robot program), formatted "name(arg,arg)", in order. Camera frame
/// reads are counted, not logged (they come from a thread at frame rate).
std::vector<std::string> calls();
/// Calls whose name starts with `prefix`.
std::vector<std::string> calls_starting(const std::string& prefix);
int frames_read();

}  // namespace fake_khepera
