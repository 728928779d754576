#include "campaign.hpp"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli.hpp"

namespace coop::cli {

namespace fs = std::filesystem;

std::vector<std::string> g_command_line;

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::uint64_t fnv1a(std::uint64_t h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

nlohmann::ordered_json& manifest_key(nlohmann::ordered_json& j, const char* key) {
  if (!j.is_object() || !j.contains(key))
    throw std::runtime_error(std::string("missing key '") + key + "'");
  return j[key];
}

std::string manifest_text(const nlohmann::ordered_json& j) {
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + '\n';
}

namespace {

std::string manifest_json(const BatchManifest& m) {
  nlohmann::ordered_json j = {{"version", m.version}, {"command", m.command}};
  j["scenarios"] = nlohmann::ordered_json::array();
  for (const ManifestScenario& s : m.scenarios)
    j["scenarios"].push_back({{"label", s.label},
                              {"file", s.file},
                              {"hash", s.hash},
                              {"base_seed", s.base_seed},
                              {"trials", s.trials},
                              {"overrides", s.overrides}});
  return manifest_text(j);
}

}  // namespace

std::vector<std::string> scenario_chain(const std::string& path) {
  // The loader has already accepted the file, so `extends:` is a top-level file name.
  std::vector<std::string> chain{path};
  fs::path current = path;
  for (int depth = 0; depth < 64; ++depth) {
    const YAML::Node doc = YAML::LoadFile(current.string());
    if (!doc.IsMap() || !doc["extends"]) break;
    current = current.parent_path() / doc["extends"].as<std::string>();
    chain.push_back(current.lexically_normal().string());
  }
  return chain;
}

std::string scenario_hash(const std::string& path, const std::vector<std::string>& overrides) {
  std::uint64_t h = 14695981039346656037ull;
  for (const std::string& f : scenario_chain(path)) {
    h = fnv1a(h, read_all(f));
    h = fnv1a(h, std::string(1, '\0'));
  }
  for (const std::string& o : overrides) h = fnv1a(h, "--set " + o + '\n');
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::optional<BatchManifest> read_manifest(const std::string& dir) {
  const fs::path p = fs::path(dir) / "batch.json";
  if (!fs::exists(p)) return std::nullopt;
  try {
    std::ifstream in(p);
    nlohmann::ordered_json n = nlohmann::ordered_json::parse(in);
    BatchManifest m;
    m.version = n.value("version", "");
    m.command = n.value("command", "");
    for (nlohmann::ordered_json& s : manifest_key(n, "scenarios"))
      m.scenarios.push_back(
          ManifestScenario{manifest_key(s, "label").get<std::string>(), s.value("file", ""),
                           s.value("hash", ""), s.value("base_seed", std::uint64_t{0}),
                           s.value("trials", 0), s.value("overrides", std::vector<std::string>{})});
    return m;
  } catch (const std::exception& e) {
    throw std::runtime_error(p.string() + ": bad batch manifest: " + e.what());
  }
}

void write_manifest(const std::string& dir, const BatchManifest& m) {
  BatchManifest merged = read_manifest(dir).value_or(BatchManifest{});
  merged.version = m.version;
  merged.command = m.command;
  for (const ManifestScenario& s : m.scenarios) {
    bool replaced = false;
    for (ManifestScenario& old : merged.scenarios)
      if (old.label == s.label) old = s, replaced = true;
    if (!replaced) merged.scenarios.push_back(s);
    // The files as they were when the trials ran, for the report and for repeating the batch.
    const fs::path copy = fs::path(dir) / "scenarios" / trial::safe_file_name(s.label);
    fs::create_directories(copy);
    for (const std::string& f : scenario_chain(s.file))
      trial::write_file_atomic((copy / fs::path(f).filename()).string(), read_all(f));
  }
  fs::create_directories(dir);
  trial::write_file_atomic((fs::path(dir) / "batch.json").string(), manifest_json(merged));
}

std::map<int, trial::TrialRecord> scan_records(const std::string& dir, const std::string& label) {
  std::map<int, trial::TrialRecord> out;
  const fs::path folder = fs::path(dir) / "trials" / trial::safe_file_name(label);
  if (!fs::is_directory(folder)) return out;
  for (const fs::directory_entry& f : fs::directory_iterator(folder)) {
    const std::string name = f.path().filename().string();
    if (f.path().extension() != ".json" || name.rfind("trial_", 0) != 0) continue;
    try {
      for (trial::TrialRecord& r : trial::read_records_jsonl(f.path().string()))
        out[r.trial] = std::move(r);
    } catch (const trial::RecordSchemaError& e) {
      // Made by another coop: running the trial again would overwrite it.
      throw InputError(std::string(e.what()) + "; resume refused");
    } catch (const std::exception&) {
      // An unreadable record counts as missing: the trial runs again.
    }
  }
  return out;
}

std::string shell_quote(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789-_./=:,+@%") == std::string::npos)
    return w;
  std::string out = "'";
  for (char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string shell_command(const std::vector<std::string>& argv) {
  std::string out;
  for (const std::string& a : argv) out += (out.empty() ? "" : " ") + shell_quote(a);
  return out;
}

}  // namespace coop::cli
