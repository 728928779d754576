// load_scenario: read → parse → follow `extends:` → merge → apply --set → decode → check.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "coop/sim/scenario_loader.hpp"
#include "decode.hpp"
#include "reader.hpp"
#include "tree.hpp"

namespace coop::sim {
namespace {

namespace fs = std::filesystem;
using detail::Node;

std::string format_error(const std::string& file, int line, int column, const std::string& key_path,
                         const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += ": ";
  if (!key_path.empty()) out += key_path + ": ";
  return out + message;
}

// Reads a whole regular file, refusing devices and oversized files.
std::string read_file(const fs::path& path, const detail::Where& asked_at,
                      const std::string& key_path) {
  std::error_code ec;
  const std::string shown = path.string();
  if (!fs::exists(path, ec)) {
    if (asked_at.file.empty()) throw ScenarioError(shown, 0, 0, "", "no such scenario file");
    detail::fail(asked_at, key_path, "no such file: " + shown);
  }
  if (!fs::is_regular_file(path, ec)) {
    if (asked_at.file.empty()) throw ScenarioError(shown, 0, 0, "", "not a regular file");
    detail::fail(asked_at, key_path, "not a regular file: " + shown);
  }
  // /proc files report size 0 and are read as empty; oversized files are refused unread.
  const auto size = fs::file_size(path, ec);
  if (!ec && size > detail::kMaxFileBytes) {
    throw ScenarioError(shown, 0, 0, "",
                        "file larger than " + std::to_string(detail::kMaxFileBytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(shown, 0, 0, "", "cannot open the file");
  std::string text(ec ? 0 : static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

// Resolves `extends:` of `doc` (found in directory `dir`): returns the merged tree.
Node resolve_extends(Node doc, const fs::path& dir, std::vector<std::string>& chain) {
  auto it = std::find_if(doc.children.begin(), doc.children.end(),
                         [](const Node& child) { return child.key == "extends"; });
  if (it == doc.children.end()) return doc;
  const Node extends = *it;
  doc.children.erase(it);
  if (!extends.is_scalar() || extends.scalar.empty()) {
    detail::fail(extends.where, "extends", "expected a file name (relative to this file)");
  }
  if (static_cast<int>(chain.size()) >= detail::kMaxExtendsChain) {
    detail::fail(extends.where, "extends",
                 "extends chain longer than " + std::to_string(detail::kMaxExtendsChain));
  }
  const fs::path parent = dir / extends.scalar;
  const std::string text = read_file(parent, extends.where, "extends");
  std::error_code ec;
  const std::string canonical = fs::weakly_canonical(parent, ec).string();
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end()) {
    std::string cycle;
    for (const auto& file : chain) cycle += file + " → ";
    detail::fail(extends.where, "extends", "extends cycle: " + cycle + canonical);
  }
  chain.push_back(canonical);
  Node base =
      resolve_extends(detail::parse_yaml(text, parent.string()), parent.parent_path(), chain);
  chain.pop_back();
  detail::merge_into(base, doc);
  return base;
}

Scenario finish(Node doc, const fs::path& dir, const std::string& name,
                const std::vector<std::string>& chain_start,
                const std::vector<Override>& overrides) {
  std::vector<std::string> chain = chain_start;
  Node root = resolve_extends(std::move(doc), dir, chain);
  for (const Override& o : overrides) detail::apply_override(root, o.key_path, o.value);
  if (root.children.empty()) {
    throw ScenarioError(name, 0, 0, "",
                        "the scenario is empty: no keys at all (an empty file, or only comments)");
  }
  Scenario scenario = detail::decode_scenario(root);
  detail::check_scenario(scenario, root);
  scenario.source_file = name;
  return scenario;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, int column, std::string key_path,
                             std::string what)
    : std::runtime_error(format_error(file, line, column, key_path, what)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_path_(std::move(key_path)) {}

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    throw ScenarioError("--set", 0, 0, "", "expected key.path=value, got '" + text + "'");
  }
  Override out{text.substr(0, eq), text.substr(eq + 1)};
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  out.key_path.erase(out.key_path.begin(),
                     std::find_if(out.key_path.begin(), out.key_path.end(), not_space));
  out.key_path.erase(std::find_if(out.key_path.rbegin(), out.key_path.rend(), not_space).base(),
                     out.key_path.end());
  for (const std::string& part : detail::split_path(out.key_path)) {
    if (part.empty()) {
      throw ScenarioError("--set", 0, 0, out.key_path,
                          "empty key in '" + text + "' (expected key.path=value)");
    }
  }
  return out;
}

Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides) {
  const fs::path file(path);
  const std::string text = read_file(file, detail::Where{}, "");
  std::error_code ec;
  const std::vector<std::string> chain{fs::weakly_canonical(file, ec).string()};
  return finish(detail::parse_yaml(text, path), file.parent_path(), path, chain, overrides);
}

Scenario load_scenario_text(const std::string& yaml, const std::string& name,
                            const std::vector<Override>& overrides) {
  return finish(detail::parse_yaml(yaml, name), fs::path("."), name, {}, overrides);
}

}  // namespace coop::sim
