// The scenario document as a plain tree that remembers where each value came from (file, line,
// column), so errors still point at the right file after `extends:` merging and `--set`.
#pragma once

#include <string>
#include <vector>

namespace coop::sim::detail {

/// Where a key or value was written. line/column are 1-based; 0 when unknown (e.g. --set).
struct Where {
  std::string file;
  int line = 0;
  int column = 0;
};

struct Node {
  enum class Kind { kNull, kScalar, kMap, kSeq };
  Kind kind = Kind::kNull;
  std::string scalar;  ///< kScalar: the text as written
  Where where;         ///< of the value
  std::string key;     ///< set on a map's children
  Where key_where;     ///< of that key
  std::vector<Node> children;

  bool is_map() const { return kind == Kind::kMap; }
  bool is_seq() const { return kind == Kind::kSeq; }
  bool is_null() const { return kind == Kind::kNull; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  const Node* find(const std::string& child_key) const;
  Node* find(const std::string& child_key);
};

/// Input limits: they keep hostile or broken files (billion laughs, deep nesting, /dev/zero)
/// from exhausting memory or the stack.
constexpr std::size_t kMaxFileBytes = 256 * 1024;
constexpr int kMaxDepth = 64;
constexpr std::size_t kMaxNodes = 20000;
constexpr int kMaxExtendsChain = 32;

/// Parses YAML text into a tree; throws ScenarioError (malformed YAML, limits, non-scalar keys,
/// duplicate keys). An empty document gives an empty map.
Node parse_yaml(const std::string& text, const std::string& file);

/// Deep-merges `over` into `base`: maps merge key by key, anything else is replaced whole.
void merge_into(Node& base, const Node& over);

/// Applies `a.b.0.c = value` (value parsed as YAML) to the tree; missing map keys are created,
/// list indices must exist. Throws ScenarioError with file "--set".
void apply_override(Node& root, const std::string& key_path, const std::string& value);

/// The location of a key path: the deepest existing node on it (the root if none).
Where locate(const Node& root, const std::string& key_path);

/// Splits "a.b.c" at dots.
std::vector<std::string> split_path(const std::string& key_path);

}  // namespace coop::sim::detail
