// libFuzzer target for the scenario loader and what follows it. Any input must load or raise
// ScenarioError; a scenario that loads must then build its world, step one simulated second and
// evaluate the metrics (exercise.hpp). Any other exception, a crash, a leak, a timeout or a
// sanitizer report is a finding, fixed in validation. An input whose first line starts with
// "--set " also exercises parse_override and the override path. COOP_FUZZ_LOADER_ONLY=1 skips
// the world (a loader-only run: many more executions per second, for long runs of the parser).
#include <cstddef>
#include <cstdlib>
#include <cstdint>
#include <string>
#include <vector>

#include "coop/sim/scenario_loader.hpp"
#include "exercise.hpp"

namespace {
const bool kLoaderOnly = [] {
  const char* v = std::getenv("COOP_FUZZ_LOADER_ONLY");
  return v != nullptr && std::string(v) == "1";
}();
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<coop::sim::Override> overrides;
  try {
    if (text.rfind("--set ", 0) == 0) {
      const std::size_t end = text.find('\n');
      overrides.push_back(coop::sim::parse_override(text.substr(6, end - 6)));
      text = end == std::string::npos ? std::string() : text.substr(end + 1);
    }
    const coop::sim::Scenario scenario =
        coop::sim::load_scenario_text(text, "fuzz.yaml", overrides);
    if (!kLoaderOnly) coop::testing::exercise_scenario(scenario, 1.0);
  } catch (const coop::sim::ScenarioError&) {
    // Expected for bad input.
  }
  return 0;
}
