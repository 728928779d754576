// Typed, checked reading of the scenario tree: every value is read through a MapReader, which
// knows the key path, reports wrong types and out-of-range values at the value's location, and
// reports keys nobody asked for (with the nearest known key as a suggestion).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "coop/sim/scenario.hpp"
#include "tree.hpp"

namespace coop::sim::detail {

[[noreturn]] void fail(const Where& at, const std::string& key_path, const std::string& message);

/// The allowed interval of a number; open ends exclude the bound.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::string unit;  ///< for messages only

  static Bounds any() { return Bounds{}; }
  static Bounds positive(std::string unit = "") {
    return Bounds{0.0, std::numeric_limits<double>::infinity(), true, false, std::move(unit)};
  }
  static Bounds non_negative(std::string unit = "") {
    return Bounds{0.0, std::numeric_limits<double>::infinity(), false, false, std::move(unit)};
  }
  static Bounds closed(double lo, double hi, std::string unit = "") {
    return Bounds{lo, hi, false, false, std::move(unit)};
  }
  static Bounds open(double lo, double hi, std::string unit = "") {
    return Bounds{lo, hi, true, true, std::move(unit)};
  }
  bool contains(double v) const;
  std::string describe() const;
};

/// The closest of `known` to `word` by edit distance, or "" if none is plausibly meant.
std::string nearest(const std::string& word, const std::vector<std::string>& known);

class MapReader {
 public:
  /// `node` must be a map (or null, read as empty); `path` is its key path ("" for the root).
  MapReader(const Node& node, std::string path);

  const std::string& path() const { return path_; }
  std::string child_path(const std::string& key) const;

  /// Marks `key` as known and returns its node, or nullptr if absent.
  const Node* take(const std::string& key);

  /// Numbers take their range from the key's row of scenario_key_ranges().
  void number(const std::string& key, double& out);
  /// Reads degrees, stores radians; the range is in degrees.
  void angle_deg(const std::string& key, double& out_rad);
  void integer(const std::string& key, int& out);
  void unsigned64(const std::string& key, std::uint64_t& out);
  void boolean(const std::string& key, bool& out);
  void text(const std::string& key, std::string& out);
  void colour(const std::string& key, Rgb8& out);
  /// Returns the index of the value among `names`; `out` is left alone if absent.
  void choice(const std::string& key, const std::vector<std::string>& names, int& out);

  /// Reports the first key not taken.
  void finish() const;

 private:
  const Node& node_;
  std::string path_;
  std::vector<std::string> known_;
};

/// The bounds of `key_path`'s row in scenario_key_ranges(); throws std::logic_error if it has
/// none (a numeric key added without its range is a programming error).
Bounds table_bounds(const std::string& key_path);

/// Scalar conversions with the error at the node.
double to_number(const Node& node, const std::string& path, const Bounds& bounds);
int to_integer(const Node& node, const std::string& path, const Bounds& bounds);

}  // namespace coop::sim::detail
