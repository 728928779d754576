// libFuzzer target for the scenario loader. Any input must load or raise ScenarioError; any
// other exception, a crash, a leak or a sanitizer report is a finding. An input whose first line
// starts with "--set " also exercises parse_override and the override path.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "coop/sim/scenario_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<coop::sim::Override> overrides;
  try {
    if (text.rfind("--set ", 0) == 0) {
      const std::size_t end = text.find('\n');
      overrides.push_back(coop::sim::parse_override(text.substr(6, end - 6)));
      text = end == std::string::npos ? std::string() : text.substr(end + 1);
    }
    coop::sim::load_scenario_text(text, "fuzz.yaml", overrides);
  } catch (const coop::sim::ScenarioError&) {
    // Expected for bad input.
  }
  return 0;
}
