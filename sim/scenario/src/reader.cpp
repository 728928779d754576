#include "reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include <stdexcept>

#include "coop/platform/math.hpp"
#include "coop/sim/key_ranges.hpp"
#include "coop/sim/scenario_loader.hpp"

namespace coop::sim::detail {
namespace {

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string kind_name(const Node& node) {
  switch (node.kind) {
    case Node::Kind::kNull:
      return "nothing";
    case Node::Kind::kScalar:
      return "'" + node.scalar + "'";
    case Node::Kind::kMap:
      return "a map";
    case Node::Kind::kSeq:
      return "a list";
  }
  return "?";
}

[[noreturn]] void wrong_type(const Node& node, const std::string& path, const std::string& want) {
  fail(node.where, path, "expected " + want + ", got " + kind_name(node));
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

void fail(const Where& at, const std::string& key_path, const std::string& message) {
  throw ScenarioError(at.file, at.line, at.column, key_path, message);
}

bool Bounds::contains(double v) const {
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Bounds::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  const std::string u = unit.empty() ? "" : " " + unit;
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " +
           format_number(hi) + (hi_open ? ")" : "]") + u;
  }
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + format_number(lo) + u;
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + format_number(hi) + u;
  return "finite";
}

std::string nearest(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& candidate : known) {
    std::size_t d = edit_distance(word, candidate);
    // "mass" for "mass_kg": the unit suffix left off.
    if (!word.empty() && candidate.rfind(word + "_", 0) == 0) d = std::min<std::size_t>(d, 1);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

Bounds table_bounds(const std::string& key_path) {
  const KeyRange* r = find_key_range(key_path);
  if (!r)
    throw std::logic_error(key_path + ": numeric scenario key without a row in the range table");
  return Bounds{r->lo, r->hi, r->lo_open, r->hi_open, r->unit};
}

double to_number(const Node& node, const std::string& path, const Bounds& bounds) {
  if (!node.is_scalar()) wrong_type(node, path, "a number");
  std::string text = node.scalar;
  if (!text.empty() && text[0] == '+') text.erase(0, 1);
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (text.empty() || result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
    wrong_type(node, path, "a number");
  }
  if (!bounds.contains(value)) {
    fail(node.where, path, format_number(value) + " is out of range: must be " + bounds.describe());
  }
  return value;
}

int to_integer(const Node& node, const std::string& path, const Bounds& bounds) {
  if (!node.is_scalar()) wrong_type(node, path, "a whole number");
  const std::string& text = node.scalar;
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (text.empty() || result.ec != std::errc() || result.ptr != end ||
      value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    wrong_type(node, path, "a whole number");
  }
  if (!bounds.contains(static_cast<double>(value))) {
    fail(node.where, path,
         std::to_string(value) + " is out of range: must be " + bounds.describe());
  }
  return static_cast<int>(value);
}

MapReader::MapReader(const Node& node, std::string path) : node_(node), path_(std::move(path)) {
  if (!node.is_map() && !node.is_null()) wrong_type(node, path_.empty() ? "(top)" : path_, "a map");
}

std::string MapReader::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

const Node* MapReader::take(const std::string& key) {
  known_.push_back(key);
  return node_.find(key);
}

void MapReader::number(const std::string& key, double& out) {
  const std::string path = child_path(key);
  const Bounds bounds = table_bounds(path);
  if (const Node* n = take(key)) out = to_number(*n, path, bounds);
}

void MapReader::angle_deg(const std::string& key, double& out_rad) {
  const std::string path = child_path(key);
  const Bounds bounds = table_bounds(path);
  if (const Node* n = take(key)) out_rad = to_number(*n, path, bounds) * kPi / 180.0;
}

void MapReader::integer(const std::string& key, int& out) {
  const std::string path = child_path(key);
  const Bounds bounds = table_bounds(path);
  if (const Node* n = take(key)) out = to_integer(*n, path, bounds);
}

void MapReader::unsigned64(const std::string& key, std::uint64_t& out) {
  const Node* n = take(key);
  if (!n) return;
  if (!n->is_scalar()) wrong_type(*n, child_path(key), "a whole number >= 0");
  const std::string& text = n->scalar;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, out);
  if (text.empty() || result.ec != std::errc() || result.ptr != end) {
    wrong_type(*n, child_path(key), "a whole number >= 0");
  }
}

void MapReader::boolean(const std::string& key, bool& out) {
  const Node* n = take(key);
  if (!n) return;
  if (n->is_scalar()) {
    std::string t = n->scalar;
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
    if (t == "true" || t == "yes" || t == "on") {
      out = true;
      return;
    }
    if (t == "false" || t == "no" || t == "off") {
      out = false;
      return;
    }
  }
  wrong_type(*n, child_path(key), "true or false");
}

void MapReader::text(const std::string& key, std::string& out) {
  const Node* n = take(key);
  if (!n) return;
  if (!n->is_scalar()) wrong_type(*n, child_path(key), "a string");
  out = n->scalar;
}

void MapReader::colour(const std::string& key, Rgb8& out) {
  const Node* n = take(key);
  if (!n) return;
  const std::string path = child_path(key);
  if (!n->is_seq() || n->children.size() != 3) wrong_type(*n, path, "a colour [r, g, b]");
  const Bounds channel = Bounds::closed(0, 255);
  out.r = static_cast<std::uint8_t>(to_integer(n->children[0], path + ".0", channel));
  out.g = static_cast<std::uint8_t>(to_integer(n->children[1], path + ".1", channel));
  out.b = static_cast<std::uint8_t>(to_integer(n->children[2], path + ".2", channel));
}

void MapReader::choice(const std::string& key, const std::vector<std::string>& names, int& out) {
  const Node* n = take(key);
  if (!n) return;
  const std::string path = child_path(key);
  std::string options;
  for (const auto& name : names) options += (options.empty() ? "" : ", ") + name;
  if (!n->is_scalar()) wrong_type(*n, path, "one of " + options);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (n->scalar == names[i]) {
      out = static_cast<int>(i);
      return;
    }
  }
  const std::string guess = nearest(n->scalar, names);
  fail(n->where, path,
       "unknown value '" + n->scalar + "'" +
           (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; expected one of " +
           options);
}

void MapReader::finish() const {
  for (const auto& child : node_.children) {
    if (std::find(known_.begin(), known_.end(), child.key) != known_.end()) continue;
    const std::string guess = nearest(child.key, known_);
    std::string message = "unknown key '" + child.key + "'";
    if (!guess.empty()) {
      message += " (did you mean '" + guess + "'?)";
    } else {
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      message += "; known keys here: " + list;
    }
    fail(child.key_where, child_path(child.key), message);
  }
}

}  // namespace coop::sim::detail
