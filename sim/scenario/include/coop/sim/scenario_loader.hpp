// Loading and validating scenario files (YAML).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "coop/sim/scenario.hpp"

namespace coop::sim {

/// A scenario error: names the file, line, column (1-based; 0 if unknown) and key path.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, int column, std::string key_path, std::string what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key_path() const { return key_path_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_path_;
};

/// One `--set a.b.c=value` override (value parsed as YAML).
struct Override {
  std::string key_path;
  std::string value;
};

/// Parses "a.b.c=value"; throws ScenarioError (file "--set") if malformed.
Override parse_override(const std::string& text);

/// Loads a scenario file, following `extends:` chains (paths relative to the including file),
/// then applies overrides in order. Throws ScenarioError on any problem.
Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides = {});

/// The same from YAML text already in memory (`name` is used in messages; extends relative to
/// the current directory).
Scenario load_scenario_text(const std::string& yaml, const std::string& name,
                            const std::vector<Override>& overrides = {});

}  // namespace coop::sim
