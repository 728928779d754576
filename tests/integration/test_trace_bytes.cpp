// Pixel mode's trace bytes are the reference: speed work must not move them. The constants are
// the FNV-1a hashes of the trace files that main's build wrote before the lazy noise and the
// FrameSource detector (`coop run scenarios/exp_a.yaml --trial 1 --set
// experiment.time_limit_s=12`, and the same for exp_c), with the lab files' wide-angle eye at
// 5.333 Hz. A change to the lab files or the physics moves them: re-take them from the build
// before the change, never from the change itself. The bytes hold on the reference platform
// only (Debian 12 x86-64, Box2D 2.4.1): ctest registers that test with the label
// reference-platform where COOP_REFERENCE_TESTS is ON (README, "Tests"); the
// same-seed-same-bytes test runs everywhere.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/record.hpp"
#include "coop/trial/trial.hpp"
#include "temp_dir.hpp"
#include "trial_context.hpp"

namespace coop::trial {
namespace {

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::uint64_t trace_hash(const char* file, const std::vector<sim::Override>& extra = {}) {
  std::vector<sim::Override> overrides = {{"experiment.time_limit_s", "12"}};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  TrialOptions opt;
  opt.trial = 1;
  const TrialOutput out = run_trial(sim::load_scenario(file, overrides), opt,
                                    coop::test_support::trial_render_context());
  const test_support::TempDir dir;
  const std::string path = (dir / "trace.csv").string();
  write_trace_csv(out.trace, path);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return fnv1a(bytes);
}

TEST(TraceBytes, ReferencePlatformPixelModeTracesAreMainsBytes) {
  // BACKOFF's look for red (lab.yaml's backoff_look_m, calibration.md's fifth round) changes
  // A's trial 1 from 8.25 s on; without it the bytes are main's before it.
  EXPECT_EQ(trace_hash("scenarios/exp_a.yaml", {{"behavior.backoff_look_m", "0"}}),
            0xf5d8bd0238717ecdull);
  EXPECT_EQ(trace_hash("scenarios/exp_a.yaml"), 0xda6abcedc8774b91ull);  // patches, arena 1
  // The seventh round's switches (narrow_end_go_around, align_yield_docked) act later than
  // these 12 s; switched off, the bytes are main's before them.
  EXPECT_EQ(trace_hash("scenarios/exp_a.yaml", {{"behavior.narrow_end_go_around", "0"},
                                                {"behavior.align_yield_docked", "0"}}),
            0xda6abcedc8774b91ull);
  // The eighth round's switches (unseen_box_trial_push, peer_ahead_backoff) need several
  // dockings without points, or a robot docked behind its peer: off, the bytes are the same.
  EXPECT_EQ(trace_hash("scenarios/exp_c.yaml", {{"behavior.unseen_box_trial_push", "0"},
                                                {"behavior.peer_ahead_backoff", "0"}}),
            0x4ab7678695716f67ull);
  EXPECT_EQ(trace_hash("scenarios/exp_c.yaml"), 0x4ab7678695716f67ull);  // cubes, arena 2
}

TEST(TraceBytes, ProjectedModeIsDeterministicAndDiffersFromPixels) {
  const std::vector<sim::Override> projected = {{"observer.mode", "projected"},
                                                {"eye.mode", "projected"}};
  const std::uint64_t a = trace_hash("scenarios/exp_a.yaml", projected);
  EXPECT_EQ(a, trace_hash("scenarios/exp_a.yaml", projected));
  EXPECT_NE(a, 0xf5d8bd0238717ecdull);
}

}  // namespace
}  // namespace coop::trial
