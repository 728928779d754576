// The robot file: what one Khepera IV needs to join a trial. C++14.
//
// A strict subset of YAML (so any YAML tool can read it too): `key: value` lines, `#` comments,
// and one `behavior:` block whose indented `key: value` lines use the same keys as a scenario's
// `behavior:` map (behaviors/params.hpp). Parsed by hand: the robot build stays free of
// yaml-cpp (not in the K-Team SDK, and one less static armhf dependency).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/behaviors/controller.hpp"
#include "coop/behaviors/params.hpp"
#include "coop/platform/link_faults.hpp"
#include "coop/platform/types.hpp"

namespace coop {

/// A robot-file error: file, 1-based line (0 = the whole file) and key.
class RobotFileError : public std::runtime_error {
 public:
  RobotFileError(const std::string& file, int line, const std::string& key,
                 const std::string& message);
  std::string file;
  int line;
  std::string key;
};

struct RobotFile {
  int robot_id = -1;                             ///< required, 0–65535
  std::string key_file;                          ///< required; relative to the robot file
  std::string observer_listen = "0.0.0.0:5600";  ///< where the Observer's points arrive
  std::string observer_host;                     ///< if set, points from elsewhere are ignored
  std::string peer_listen = "0.0.0.0:5601";      ///< where peers' status flags arrive
  std::vector<std::string> peers;                ///< host:port of every peer
  std::string log_file;                          ///< default coop-robot-<id>.log
  double tick_hz = 50.0;                         ///< control rate
  double duration_s = 0.0;                       ///< stop after this long; 0 = until a signal
  std::uint64_t seed = 1;                        ///< the Controller's random choices
  BehaviorState initial_state = BehaviorState::kSearch;
  Rgb8 marker{0, 0, 255};  ///< top LED colour the Observer tracks
  bool camera = true;      ///< false: no camera (bench tests)
  /// No control tick for this long → safe stop (a simulator on a busy PC may need more).
  double watchdog_s = 0.2;
  /// Faults injected on what this robot receives (Observer points and peer flags), seeded by
  /// `seed`: link_loss, link_duplicate, link_reorder, link_delay_s, link_reorder_hold_s.
  LinkFaults link;
  BehaviorParams behavior;
};

/// Parses robot-file text; `file` names it in errors. Throws RobotFileError.
RobotFile parse_robot_file(const std::string& text, const std::string& file);
/// Reads and parses a robot file; relative key_file/log paths are resolved against its folder.
RobotFile load_robot_file(const std::string& path);

/// "search", "ready_to_push", ... (the names coop-robot accepts for initial_state).
bool behavior_state_from_name(const std::string& name, BehaviorState* out);

}  // namespace coop
