#include "tree.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstring>

#include "coop/sim/scenario_loader.hpp"

namespace coop::sim::detail {
namespace {

Where where_of(const YAML::Mark& mark, const std::string& file) {
  // yaml-cpp marks are 0-based; a null mark (-1) means unknown.
  if (mark.line < 0 || mark.column < 0) return Where{file, 0, 0};
  return Where{file, mark.line + 1, mark.column + 1};
}

struct Converter {
  const std::string& file;
  std::size_t nodes = 0;

  Node convert(const YAML::Node& y, const std::string& path, int depth) {
    const Where at = where_of(y.Mark(), file);
    if (depth > kMaxDepth) {
      const std::string shown = path.size() > 40 ? path.substr(0, 40) + "..." : path;
      throw ScenarioError(file, at.line, at.column, shown,
                          "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    }
    if (++nodes > kMaxNodes) {
      // Aliases are expanded here, so a small file can still blow up ("billion laughs").
      throw ScenarioError(file, at.line, at.column, path,
                          "document too large (more than " + std::to_string(kMaxNodes) +
                              " values after expanding aliases)");
    }
    Node out;
    out.where = at;
    switch (y.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null:
        out.kind = Node::Kind::kNull;
        break;
      case YAML::NodeType::Scalar:
        out.kind = Node::Kind::kScalar;
        out.scalar = y.Scalar();
        break;
      case YAML::NodeType::Sequence: {
        out.kind = Node::Kind::kSeq;
        int index = 0;
        for (const auto& item : y) {
          out.children.push_back(convert(item, join(path, std::to_string(index++)), depth + 1));
        }
        break;
      }
      case YAML::NodeType::Map:
        out.kind = Node::Kind::kMap;
        for (const auto& item : y) convert_entry(item.first, item.second, path, depth, out);
        break;
    }
    return out;
  }

  void convert_entry(const YAML::Node& key, const YAML::Node& value, const std::string& path,
                     int depth, Node& map) {
    const Where key_at = where_of(key.Mark(), file);
    if (!key.IsScalar()) {
      throw ScenarioError(file, key_at.line, key_at.column, path, "keys must be plain words");
    }
    const std::string name = key.Scalar();
    const std::string child_path = join(path, name);
    if (map.find(name)) {
      throw ScenarioError(file, key_at.line, key_at.column, child_path, "duplicate key");
    }
    Node child = convert(value, child_path, depth + 1);
    // `key:` with no value has no useful mark of its own: point at the key.
    if (child.is_null() && child.where.line == 0) child.where = key_at;
    child.key = name;
    child.key_where = key_at;
    map.children.push_back(std::move(child));
  }

  static std::string join(const std::string& path, const std::string& part) {
    return path.empty() ? part : path + "." + part;
  }
};

// yaml-cpp needs seconds for a few hundred kilobytes of '[' before its own depth guard fires:
// refuse deep flow nesting ([ and {) up front. A rough scan (quotes and comments skipped) is
// enough: it only has to bound the depth, the parser still judges the syntax.
void check_flow_depth(const std::string& text, const std::string& file) {
  int depth = 0, line = 1, column = 0;
  char quote = 0, previous = '\n', significant = '\n';
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      comment = false;
    } else if (comment) {
      continue;
    } else if (quote) {
      if (quote == '"' && c == '\\') {
        ++i;
        ++column;
      } else if (c == quote) {
        quote = 0;
      }
    } else if ((c == '"' || c == '\'') && std::strchr(" \t\n[{,", previous)) {
      quote = c;
    } else if (c == '#' && std::strchr(" \t\n", previous)) {
      comment = true;
    } else if (c == '[' || c == '{') {
      if (depth > 0 || std::strchr("\n:-?[{,", significant)) ++depth;
      if (depth > kMaxDepth) {
        throw ScenarioError(file, line, column, "",
                            "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    previous = c;
    if (c != ' ' && c != '\t') significant = c;
  }
}

bool is_index(const std::string& s) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

void mark_all(Node& node, const Where& at) {
  node.where = at;
  if (!node.key.empty()) node.key_where = at;
  for (auto& child : node.children) mark_all(child, at);
}

}  // namespace

const Node* Node::find(const std::string& child_key) const {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& child : children) {
    if (child.key == child_key) return &child;
  }
  return nullptr;
}

Node* Node::find(const std::string& child_key) {
  return const_cast<Node*>(static_cast<const Node*>(this)->find(child_key));
}

Node parse_yaml(const std::string& text, const std::string& file) {
  if (text.size() > kMaxFileBytes) {
    throw ScenarioError(file, 0, 0, "",
                        "file larger than " + std::to_string(kMaxFileBytes) + " bytes");
  }
  check_flow_depth(text, file);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const Where at = where_of(e.mark, file);
    // yaml-cpp's words for a tab say nothing of tabs; a tab in the indentation is the usual cause.
    int line = 1;
    for (std::size_t start = 0; start < text.size() && line <= std::max(at.line, 1); ++line) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      const std::size_t lead = text.find_first_not_of(" \t", start);
      const std::size_t tab = text.find('\t', start);
      if (tab < std::min(lead, end)) {
        throw ScenarioError(file, line, static_cast<int>(tab - start) + 1, "",
                            "a tab in the indentation: YAML indents with spaces only");
      }
      start = end + 1;
    }
    throw ScenarioError(file, at.line, at.column, "", "malformed YAML: " + e.msg);
  }
  Converter converter{file};
  Node root = converter.convert(doc, "", 0);
  if (root.is_null()) {
    root.kind = Node::Kind::kMap;  // an empty file is an empty scenario
    root.where = Where{file, 1, 1};
  }
  if (!root.is_map()) {
    throw ScenarioError(file, root.where.line, root.where.column, "",
                        "a scenario file must be a map of keys (arena:, box:, ...)");
  }
  return root;
}

void merge_into(Node& base, const Node& over) {
  if (!base.is_map() || !over.is_map()) {
    const std::string key = base.key;
    const Where key_where = base.key_where;
    base = over;
    if (!key.empty()) {
      base.key = key;
      base.key_where = over.key.empty() ? key_where : over.key_where;
    }
    return;
  }
  base.where = over.where;
  if (!over.key.empty()) base.key_where = over.key_where;
  for (const auto& child : over.children) {
    if (Node* existing = base.find(child.key)) {
      merge_into(*existing, child);
    } else {
      base.children.push_back(child);
    }
  }
}

std::vector<std::string> split_path(const std::string& key_path) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : key_path) {
    if (c == '.') {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  return parts;
}

void apply_override(Node& root, const std::string& key_path, const std::string& value) {
  const Where set_at{"--set", 0, 0};
  Node parsed;
  try {
    parsed = Converter{set_at.file}.convert(YAML::Load(value), key_path, 1);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(set_at.file, 0, 0, key_path,
                        "value '" + value + "' is not valid YAML: " + e.msg);
  }
  mark_all(parsed, set_at);

  Node* node = &root;
  std::string walked;
  for (const std::string& part : split_path(key_path)) {
    if (part.empty()) throw ScenarioError(set_at.file, 0, 0, key_path, "empty key in path");
    walked += (walked.empty() ? "" : ".") + part;
    if (node->is_seq() || (node->is_null() && is_index(part))) {
      if (!node->is_seq() || !is_index(part) || std::stoul(part) >= node->children.size()) {
        throw ScenarioError(set_at.file, 0, 0, walked,
                            "no such list entry (the list has " +
                                std::to_string(node->children.size()) + " entries, from 0)");
      }
      node = &node->children[std::stoul(part)];
      continue;
    }
    if (node->is_null()) node->kind = Node::Kind::kMap;
    if (!node->is_map()) {
      throw ScenarioError(set_at.file, 0, 0, walked, "cannot set a key inside a plain value");
    }
    Node* child = node->find(part);
    if (!child) {
      Node created;
      created.key = part;
      created.key_where = set_at;
      created.where = set_at;
      node->children.push_back(created);
      child = &node->children.back();
    }
    node = child;
  }
  const std::string key = node->key;
  *node = parsed;
  node->key = key;
  node->key_where = set_at;
}

Where locate(const Node& root, const std::string& key_path) {
  const Node* node = &root;
  for (const std::string& part : split_path(key_path)) {
    const Node* next = nullptr;
    if (node->is_map()) {
      next = node->find(part);
    } else if (node->is_seq() && is_index(part) && std::stoul(part) < node->children.size()) {
      next = &node->children[std::stoul(part)];
    }
    if (!next) break;
    node = next;
  }
  return node->where;
}

}  // namespace coop::sim::detail
