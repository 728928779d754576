// Render costs: the overhead camera's GL render + readback, the full Observer frame (lens remap,
// noise), a moving push sequence drawn incrementally and whole, a robot's eye, context creation,
// and process start-up. Medians with
// --benchmark_repetitions=N --benchmark_report_aggregates_only=true.
#include <benchmark/benchmark.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>

#include "render_fixture.hpp"

extern char** environ;

namespace coop::sim::render::test {
namespace {

// Start-up probe: run as a child with COOP_RENDER_STARTUP_PROBE set, the process creates a
// context, renders one eye frame and exits, before Google Benchmark's main runs.
const bool kProbe = [] {
  if (std::getenv("COOP_RENDER_STARTUP_PROBE") == nullptr) return false;
  {
    RenderContext ctx;
    const Scenario sc = arena1();
    SceneRenderer r(ctx, sc);
    WorldSnapshot s = snapshot_of(sc);
    s.robots[0].pose = Pose2{1.8, 1.2, deg(90)};
    benchmark::DoNotOptimize(r.render_eye(s, 0));
  }
  std::_Exit(0);
}();

RenderContext& shared_context() {
  static RenderContext ctx;
  return ctx;
}

WorldSnapshot open_view(const Scenario& sc) {
  WorldSnapshot s = snapshot_of(sc);
  s.robots[0].pose = Pose2{1.6, 0.3, deg(90)};  // box and goal ahead, not blocked
  return s;
}

void BM_OverheadRenderReadback1080p(benchmark::State& state) {
  Scenario sc = arena1();
  sc.overhead.intrinsics.distortion = Distortion{};
  SceneRenderer r(shared_context(), sc);
  const WorldSnapshot s = snapshot_of(sc);
  for (int i = 0; i < 3; ++i) r.render_overhead_rgba(s);  // warm-up: shader compilation
  for (auto _ : state) benchmark::DoNotOptimize(r.render_overhead_rgba(s).data);
}
BENCHMARK(BM_OverheadRenderReadback1080p)->Unit(benchmark::kMillisecond);

void BM_OverheadFrameNoLens(benchmark::State& state) {
  Scenario sc = arena1();
  sc.overhead.intrinsics.distortion = Distortion{};
  SceneRenderer r(shared_context(), sc);
  const WorldSnapshot s = snapshot_of(sc);
  cv::Mat out;
  OverheadOptions whole;  // the whole frame every time (nothing moves here)
  whole.incremental = false;
  for (int i = 0; i < 3; ++i) r.render_overhead(s, out, whole);
  for (auto _ : state) {
    r.render_overhead(s, out, whole);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_OverheadFrameNoLens)->Unit(benchmark::kMillisecond);

void BM_OverheadFrameFull(benchmark::State& state) {
  const Scenario sc = arena1();  // lab lens + noise SD 2
  SceneRenderer r(shared_context(), sc);
  const WorldSnapshot s = snapshot_of(sc);
  cv::Mat out;
  OverheadOptions whole;  // the whole frame every time (nothing moves here)
  whole.incremental = false;
  for (int i = 0; i < 3; ++i) r.render_overhead(s, out, whole);
  for (auto _ : state) {
    r.render_overhead(s, out, whole);
    benchmark::DoNotOptimize(out.data);
  }
  state.counters["pinhole_w"] = r.overhead_pinhole_view().size.width;
  state.counters["pinhole_h"] = r.overhead_pinhole_view().size.height;
}
BENCHMARK(BM_OverheadFrameFull)->Unit(benchmark::kMillisecond);

// An Exp A-like push at the Observer's 2 Hz: per frame the box moves 2.25 cm (0.045 m/s), the
// robots behind it too, turning a little; arg 1: spread, robot 1 searching far from the box.
// Second arg: incremental (1) or whole (0) frames. Lab lens and noise, as in a trial.
WorldSnapshot pushing(const Scenario& sc, int frame, bool spread) {
  const int k = frame % 200 < 100 ? frame % 200 : 200 - frame % 200;  // there and back
  WorldSnapshot s = snapshot_of(sc);
  const double y = 0.6 + 0.0225 * k;
  s.box.pose = Pose2{1.829 + 0.004 * k, y, 0.002 * k};
  s.robots[0].pose = Pose2{1.549 + 0.004 * k, y - 0.13, deg(90)};
  s.robots[1].pose = Pose2{2.109 + 0.004 * k, y - 0.13, deg(90 + k)};
  if (spread) s.robots[1].pose = Pose2{3.2 - 0.02 * k, 2.8 - 0.01 * k, deg(3 * k)};
  return s;
}

void BM_OverheadPushSequence(benchmark::State& state) {
  const Scenario sc = arena1();
  SceneRenderer r(shared_context(), sc);
  OverheadOptions opt;
  opt.incremental = state.range(1) != 0;
  const bool spread = state.range(0) != 0;
  cv::Mat out;
  int frame = 0;
  for (int i = 0; i < 3; ++i) r.render_overhead(pushing(sc, frame++, spread), out, opt);
  const OverheadRedraw before = r.overhead_redraw();
  for (auto _ : state) {
    r.render_overhead(pushing(sc, frame++, spread), out, opt);
    benchmark::DoNotOptimize(out.data);
  }
  const OverheadRedraw& after = r.overhead_redraw();
  const double frames = static_cast<double>(after.frames - before.frames);
  state.counters["redrawn_share"] =
      (after.pinhole_px - before.pinhole_px) / frames / r.overhead_pinhole_view().size.area();
  state.counters["whole_frames"] = static_cast<double>(after.whole_frames - before.whole_frames);
}
BENCHMARK(BM_OverheadPushSequence)
    ->ArgNames({"spread", "incremental"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

void BM_Eye192x144(benchmark::State& state) {
  const Scenario sc = arena1();
  SceneRenderer r(shared_context(), sc);
  const WorldSnapshot s = open_view(sc);
  ImageRgb img;
  for (int i = 0; i < 3; ++i) r.render_eye(s, 0, img);
  for (auto _ : state) {
    r.render_eye(s, 0, img);
    benchmark::DoNotOptimize(img.rgb.data());
  }
}
BENCHMARK(BM_Eye192x144)->Unit(benchmark::kMicrosecond);

// Both eyes then one overhead frame: one control period's camera work with two robots.
void BM_TwoEyesAndOverhead(benchmark::State& state) {
  const Scenario sc = arena1();
  SceneRenderer r(shared_context(), sc);
  WorldSnapshot s = open_view(sc);
  s.robots[1].pose = Pose2{2.2, 0.3, deg(90)};
  ImageRgb img;
  cv::Mat out;
  OverheadOptions whole;  // a static snapshot would make the incremental frame nearly free
  whole.incremental = false;
  for (int i = 0; i < 3; ++i) r.render_overhead(s, out, whole);
  for (auto _ : state) {
    r.render_eye(s, 0, img);
    r.render_eye(s, 1, img);
    r.render_overhead(s, out, whole);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_TwoEyesAndOverhead)->Unit(benchmark::kMillisecond);
// A fixed amount of work, for comparing whole-process CPU (e.g. `perf stat`) across
// LP_NUM_THREADS settings: the rasteriser threads' time is not in the CPU column above.
BENCHMARK(BM_TwoEyesAndOverhead)
    ->Name("BM_TwoEyesAndOverhead_x100")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(100);

// The lens map of the 1080p overhead camera (lab lens), built once per renderer.
void BM_LensMap1080p(benchmark::State& state) {
  const Scenario sc = arena1();
  for (auto _ : state) {
    SceneRenderer r(shared_context(), sc);
    benchmark::DoNotOptimize(r.overhead_pinhole_view().size.width);
  }
}
BENCHMARK(BM_LensMap1080p)->Unit(benchmark::kMillisecond)->Iterations(5);

// A second context in a warm process, a renderer for Arena 1 (lens map included) and the first
// (cold) frame of each camera.
void BM_ContextAndRendererCreation(benchmark::State& state) {
  const Scenario sc = arena1();
  for (auto _ : state) {
    RenderContext ctx;
    SceneRenderer r(ctx, sc);
    const WorldSnapshot s = open_view(sc);
    benchmark::DoNotOptimize(r.render_eye(s, 0));
    benchmark::DoNotOptimize(r.render_overhead(s).data);
  }
}
BENCHMARK(BM_ContextAndRendererCreation)->Unit(benchmark::kMillisecond)->Iterations(5);

// A fresh process (exec of this binary, libOSMesa loaded): context, renderer, one eye frame.
void BM_ProcessStartup(benchmark::State& state) {
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    state.SkipWithError("no /proc/self/exe");
    return;
  }
  self[n] = '\0';
  setenv("COOP_RENDER_STARTUP_PROBE", "1", 1);
  for (auto _ : state) {
    pid_t pid = 0;
    char* argv[] = {self, nullptr};
    if (posix_spawn(&pid, self, nullptr, nullptr, argv, environ) != 0) {
      state.SkipWithError("posix_spawn failed");
      break;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      state.SkipWithError("probe failed");
      break;
    }
  }
  unsetenv("COOP_RENDER_STARTUP_PROBE");
}
BENCHMARK(BM_ProcessStartup)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

}  // namespace
}  // namespace coop::sim::render::test
