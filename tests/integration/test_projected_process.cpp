// A projected trial (no frame rendered, no media) loads neither libOSMesa (and libLLVM behind
// it) nor the media module with OpenCV's imgcodecs/videoio: they are ~100 MB of a ~14 MB
// process (docs/experiments.md, Speed). Each trial runs in a forked child, which reports
// whether those libraries are in its /proc/self/maps; a pixel trial must show libOSMesa, so
// the check itself is seen to work. This executable links none of them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial.hpp"

namespace {

// Bit i: kLibraries[i] is mapped.
const std::vector<std::string> kLibraries = {"libOSMesa", "libLLVM", "coop_media",
                                             "libopencv_imgcodecs", "libopencv_videoio"};

int mapped_libraries() {
  std::ifstream maps("/proc/self/maps");
  int bits = 0;
  for (std::string line; std::getline(maps, line);)
    for (std::size_t i = 0; i < kLibraries.size(); ++i)
      if (line.find(kLibraries[i]) != std::string::npos) bits |= 1 << i;
  return bits;
}

// Runs a short Exp A trial with `overrides` in a child; the child's mapped libraries, or −1 if
// the trial failed.
int libraries_after_trial(std::vector<coop::sim::Override> overrides) {
  overrides.push_back({"experiment.time_limit_s", "3"});
  const pid_t pid = fork();
  if (pid == 0) {
    int code = 255;
    try {
      const auto sc = coop::sim::load_scenario("scenarios/exp_a.yaml", overrides);
      coop::trial::SharedRenderContext gl;
      coop::trial::TrialOptions options;
      options.trial = 1;
      coop::trial::run_trial(sc, options, gl);
      code = mapped_libraries();
    } catch (...) {
    }
    _exit(code);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status) == 255 ? -1 : WEXITSTATUS(status);
}

TEST(ProjectedProcess, LoadsNoRendererAndNoMediaLibraries) {
  ASSERT_EQ(mapped_libraries(), 0) << "the test executable itself maps one of them";
  const int bits =
      libraries_after_trial({{"observer.mode", "projected"}, {"eye.mode", "projected"}});
  ASSERT_GE(bits, 0) << "the projected trial failed";
  for (std::size_t i = 0; i < kLibraries.size(); ++i)
    EXPECT_FALSE(bits & (1 << i)) << kLibraries[i] << " is mapped after a projected trial";
}

TEST(ProjectedProcess, PixelTrialLoadsOsmesaWhenItRenders) {
  const int bits = libraries_after_trial({});
  ASSERT_GE(bits, 0) << "the pixel trial failed";
  EXPECT_TRUE(bits & 1) << "libOSMesa is not mapped after a pixel trial";
  EXPECT_FALSE(bits & 4) << "a trial without media loaded the media module";
}

}  // namespace
