// What one trial leaves behind: a record (outcome, metrics, behaviour statistics) and a trace
// (per Observer frame: the detections and the ground truth), with their file formats.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/behaviors/controller.hpp"
#include "coop/platform/link_faults.hpp"
#include "coop/platform/types.hpp"
#include "coop/sim/scenario.hpp"

namespace coop::trial {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The thesis's five metrics (docs/observer.md). NaN = not available (e.g. markers never seen).
struct MetricSet {
  double completion_time_s = kNaN;
  double path_efficiency = kNaN;           ///< D_optimal / D_actual, 0–1
  double angular_displacement_deg = kNaN;  ///< start against end
  double cumulative_ad_deg = kNaN;         ///< sum over consecutive samples
  double final_distance_mm = kNaN;         ///< box centroid to goal at the end, floor mm
};

enum class Outcome { kSuccess, kTimeout, kError };
const char* to_string(Outcome outcome);
/// "success" / "timeout" / "error"; throws std::invalid_argument naming anything else.
Outcome outcome_from_string(const std::string& text);

struct TrialRecord {
  std::string scenario;  ///< experiment name (file stem if the scenario has none)
  std::string scenario_file;
  int trial = 0;
  std::uint64_t seed = 0;  ///< the trial seed (base seed + trial index)
  Outcome outcome = Outcome::kError;
  std::string stop_reason;   ///< which stop condition ended it, or the error message
  double sim_time_s = 0.0;   ///< simulated time at the end
  double wall_time_s = 0.0;  ///< host time the trial took
  MetricSet observer;        ///< from the Observer's pixels (final distance via FloorMapper)
  MetricSet truth;           ///< from the physics' ground truth, metres → mm
  /// Share of robot-time spent in each behaviour (all robots pooled), indexed by BehaviorState.
  std::array<double, kBehaviorStateCount> time_share{};
  /// Transitions into each behaviour (all robots), indexed by BehaviorState.
  std::array<int, kBehaviorStateCount> transitions_into{};
  int transitions_total = 0;
  int observer_frames = 0;               ///< frames run through the pipeline
  double observer_valid_fraction = 0;    ///< of those, frames with both markers and the goal
  double markers_valid_fraction = 0;     ///< of those, frames with both box markers
  double longest_markers_invalid_s = 0;  ///< longest stretch without both markers, seconds
  double box_moved_m = 0;                ///< ground truth: box centroid, start to end, metres
  double box_turned_deg = 0;             ///< ground truth: |box heading change|, start to end
  int placement_attempts = 0;
  sim::Pose2 start_box, start_goal;  ///< the drawn placement
  /// Sizes for drawing the plots without the scenario file: arena (width, length), box
  /// (length, width), goal footprint (x, y), metres.
  sim::Vec2 arena_size, box_size, goal_size;
  /// What a resumed batch matches finished trials by (with the seed): a hash of the scenario
  /// files and --set overrides, and the software version (git describe) that ran the trial.
  std::string scenario_hash;
  std::string version;
  /// The Observer's points to the robots, and the status flags between them, all robots summed
  /// (link.* faults, docs/faults.md). Not counted by `coop run --robots-external` (the robots'
  /// logs carry their links' counters): links_counted is false and the record has no such fields.
  bool links_counted = false;
  LinkCounts observer_link, peer_link;
  /// Pushes started (COOPERATIVE PUSH and ALIGN BOX), all robots summed. Counted only with the
  /// push vote on (behavior.push_vote_k > 0), so the thesis's records keep their bytes.
  bool pushes_counted = false;
  int pushes = 0;
};

/// One Observer frame: what it published and what was true at capture.
struct TraceSample {
  double time_s = 0.0;
  PixelPoint marker_a, marker_b, goal;  ///< Observer pixels
  sim::Pose2 box;                       ///< ground truth
  std::array<sim::Vec2, 2> markers{};   ///< ground-truth marker centres on the floor plane, metres
  sim::Vec2 goal_truth;
  std::vector<sim::Pose2> robots;
};

struct TrialTrace {
  std::vector<TraceSample> samples;
};

/// One robot's transition, for the transitions file.
struct RobotTransition {
  int robot_id = 0;
  Transition transition;
};

// --- Files (docs/experiments.md, "The results folder"). One table in record.cpp lists every
// field once and drives the JSON writer and reader and the records.csv writer; another lists
// the trace columns for the trace writer and reader. JSON numbers are the shortest text that
// reads back bit for bit, and NaN or ±infinity is written as null and read back as NaN; CSV
// numbers are %.17g, and NaN is an empty cell. Writers throw std::runtime_error naming the
// path when a byte did not reach the file.

/// A record whose schema_version this build does not read (a record without the key is version
/// 1). Kept apart from other bad records: a resumed batch must refuse it, not run the trial again.
struct RecordSchemaError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One record as one line of JSON (no trailing newline), with "schema_version" first.
std::string record_to_json(const TrialRecord& record);
/// Parses a line written by record_to_json; throws std::runtime_error naming `where` (file and
/// line) and the key on error, RecordSchemaError for an unknown schema_version. A key the line
/// lacks reads as NaN (reals), 0 (counts) or "" (text), except scenario, trial, seed and outcome.
TrialRecord record_from_json(const std::string& line, const std::string& where);
/// Reads every record of a JSON-lines file (blank lines skipped).
std::vector<TrialRecord> read_records_jsonl(const std::string& path);

std::string records_csv_header();
std::string record_to_csv(const TrialRecord& record);

void write_trace_csv(const TrialTrace& trace, const std::string& path);
/// Reads a trace file written by write_trace_csv; throws std::runtime_error naming the file, line
/// and column of a bad header or cell.
TrialTrace read_trace_csv(const std::string& path);

void write_transitions_csv(const std::vector<RobotTransition>& transitions,
                           const std::string& path);

/// Writes `text` to `path` so that a crash or kill at any moment leaves the old file or the whole
/// new one: a temporary file beside it (named by the process id), fsync, rename, fsync of the
/// folder. Throws on failure.
void write_file_atomic(const std::string& path, const std::string& text);

/// Flushes a written file to disk (so a record made durable after it never points at a lost one).
void fsync_file(const std::string& path);

/// A name usable as a file name: letters, digits, '-', '_', '.'; others become '_'.
std::string safe_file_name(const std::string& text);

}  // namespace coop::trial
