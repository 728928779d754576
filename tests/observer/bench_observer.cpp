// One 1920×1080 frame → detections, one thread (the Observer runs alongside the simulator).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "coop/observer/detector.hpp"
#include "scene.hpp"

namespace {

using namespace coop::observer;
using namespace coop::observer::testing;

cv::Mat full_hd_frame() {
  cv::Mat img = blank(1920, 1080);
  // A perspective-ish scene: box markers, goal, two robots, some red clutter, sensor noise.
  fill_square(img, {700.3, 800.6}, 40, 0.3, kRed);
  fill_square(img, {1150.4, 640.2}, 32, 0.3, kRed);
  cv::rectangle(img, cv::Point(1500, 200), cv::Point(1560, 255), kGreen, cv::FILLED);
  fill_disc(img, {650, 900}, 30, kDark);
  fill_disc(img, {650, 900}, 12, kBlue);
  fill_disc(img, {1100, 760}, 30, kDark);
  fill_disc(img, {1100, 760}, 12, kYellow);
  cv::RNG rng(1);
  for (int i = 0; i < 20; ++i)
    cv::circle(img, cv::Point(rng.uniform(0, 1920), rng.uniform(0, 1080)), 3, kRed, cv::FILLED);
  cv::Mat noise(img.size(), CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
  img += noise;
  return img;
}

void BM_Detect1080p(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat frame = full_hd_frame();
  Detector det(test_config());
  for (auto _ : state) {
    Detections d = det.detect(frame);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_Detect1080p)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The same without the half-resolution candidate search, for comparison.
void BM_DetectFullRes1080p(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat frame = full_hd_frame();
  DetectorOptions opt;
  opt.coarse_to_fine = false;
  Detector det(test_config(), opt);
  for (auto _ : state) {
    Detections d = det.detect(frame);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_DetectFullRes1080p)->Unit(benchmark::kMillisecond);

void BM_DetectAndOverlay1080p(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat frame = full_hd_frame();
  Detector det(test_config());
  for (auto _ : state) {
    cv::Mat over = draw_overlay(frame, det.detect(frame));
    benchmark::DoNotOptimize(over.data);
  }
}
BENCHMARK(BM_DetectAndOverlay1080p)->Unit(benchmark::kMillisecond);

}  // namespace
