// What makes a batch resumable: the scenario hash, the batch manifest (batch.json) and the scan
// of a results folder's finished trials.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coop/trial/record.hpp"

namespace coop::cli {

/// The scenario file and every file it extends, in that order (paths as found).
std::vector<std::string> scenario_chain(const std::string& path);

/// A 64-bit FNV-1a hash (16 hex digits) of the scenario files' bytes and the --set overrides:
/// what a finished trial is matched by when a batch resumes (with the seed and the version).
std::string scenario_hash(const std::string& path, const std::vector<std::string>& overrides);

/// One scenario of a batch, as batch.json records it.
struct ManifestScenario {
  std::string label;
  std::string file;
  std::string hash;
  std::uint64_t base_seed = 0;
  int trials = 0;
  std::vector<std::string> overrides;
};

/// DIR/batch.json: what the folder is meant to hold, so `coop summarize` can name missing trials
/// and the report can show the command, the version and the scenario files.
struct BatchManifest {
  std::string version;
  std::string command;  ///< the last command that ran into the folder, shell-quoted
  std::vector<ManifestScenario> scenarios;
};

std::optional<BatchManifest> read_manifest(const std::string& dir);
/// j[key] of a manifest; throws naming the key if j is no object or lacks it.
nlohmann::ordered_json& manifest_key(nlohmann::ordered_json& j, const char* key);
/// A manifest as written: two-space indent, a newline at the end.
std::string manifest_text(const nlohmann::ordered_json& j);
/// Merges `m` into DIR/batch.json (scenarios replaced by label) and writes it atomically; copies
/// each scenario's files to DIR/scenarios/<label>/.
void write_manifest(const std::string& dir, const BatchManifest& m);

/// The records under DIR/trials/<label>/, by trial index (unreadable files are skipped; a record
/// of a schema version this build does not read throws InputError: resuming would overwrite it).
std::map<int, trial::TrialRecord> scan_records(const std::string& dir, const std::string& label);

/// The command line as one shell-quoted string.
std::string shell_command(const std::vector<std::string>& argv);
std::string shell_quote(const std::string& word);

/// Set by main: the command line of this process (for the manifest and the report).
extern std::vector<std::string> g_command_line;

}  // namespace coop::cli
