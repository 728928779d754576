// coop-observe: runs the Observer's colour-blob pipeline on a webcam, a video or an image folder
// and writes every frame's detections as CSV (and optionally the overlay as video or images).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "coop/net/link.hpp"
#include "coop/observer/config_io.hpp"
#include "coop/observer/detector.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop_args.hpp"
#include "coop_tool.hpp"
#include "source.hpp"

namespace {

using namespace coop;

const char* kUsage =
    "usage: coop-observe --input SRC [options]\n"
    "  --input SRC          /dev/videoN or a camera index, a video file, or a folder of images\n"
    "  --scenario FILE      thresholds from the scenario's observer: section\n"
    "  --set key=value      scenario override (repeatable; with --scenario)\n"
    "  --config FILE        thresholds from a small YAML/JSON file (see docs/observer.md)\n"
    "  --csv FILE           per-frame detections (default: standard output)\n"
    "  --overlay-video FILE overlay video (MJPG; .avi)\n"
    "  --overlay-dir DIR    overlay images, one PNG per frame\n"
    "  --fps N              frame rate of an image folder and of the overlay video (default 10)\n"
    "  --max-frames N       stop after N frames (a camera runs until stopped otherwise)\n"
    "  --publish HOST:PORT  send each frame's points to a robot over UDP (repeatable)\n"
    "  --key FILE           pre-shared key for --publish (64 hex digits, docs/khepera4.md)\n";

struct Args {
  std::string input, scenario, config, csv, overlay_video, overlay_dir;
  std::vector<std::string> sets;
  std::vector<std::string> publish;
  std::string key;
  double fps = 10.0;
  long max_frames = -1;
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "coop-observe: " << what << "\n" << kUsage;
  std::exit(2);
}

Args parse_words(coop::tool::Args& words) {
  Args a;
  while (!words.done()) {
    const std::string k = words.next();
    coop::tool::exit_if_help_or_version(k, "coop-observe", kUsage);
    if (k == "--input")
      a.input = words.value(k);
    else if (k == "--scenario")
      a.scenario = words.value(k);
    else if (k == "--set")
      a.sets.push_back(words.value(k));
    else if (k == "--config")
      a.config = words.value(k);
    else if (k == "--csv")
      a.csv = words.value(k);
    else if (k == "--overlay-video")
      a.overlay_video = words.value(k);
    else if (k == "--overlay-dir")
      a.overlay_dir = words.value(k);
    else if (k == "--fps")
      a.fps = coop::tool::parse_positive(k, words.value(k));
    else if (k == "--max-frames")
      a.max_frames = coop::tool::parse_integer(k, words.value(k), 1, 1000000000);
    else if (k == "--publish")
      a.publish.push_back(words.value(k));
    else if (k == "--key")
      a.key = words.value(k);
    else
      throw coop::tool::UsageError("unknown option " + k);
  }
  return a;
}

Args parse(int argc, char** argv) {
  Args a = coop::tool::parse_or_fail(argc, argv, parse_words, usage_error);
  if (a.input.empty()) usage_error("--input is required");
  if (!a.scenario.empty() && !a.config.empty())
    usage_error("give --scenario or --config, not both");
  if (!a.publish.empty() && a.key.empty()) usage_error("--publish needs --key");
  return a;
}

observer::ObserverConfig thresholds(const Args& a) {
  if (!a.config.empty()) return observer::load_observer_config(a.config);
  if (!a.scenario.empty()) {
    std::vector<sim::Override> overrides;
    for (const std::string& s : a.sets) overrides.push_back(sim::parse_override(s));
    return sim::load_scenario(a.scenario, overrides).observer;
  }
  return observer::ObserverConfig{};
}

void write_header(std::ostream& out, const observer::ObserverConfig& c) {
  out << "frame,time_s";
  for (const char* p : {"a", "b", "goal"})
    out << "," << p << "_x," << p << "_y," << p << "_valid," << p << "_area";
  out << ",red_candidates";
  for (const auto& rc : c.robot_colours) {
    const std::string p = "r" + std::to_string(rc.first);
    out << "," << p << "_x," << p << "_y," << p << "_valid," << p << "_area";
  }
  out << "\n";
}

void write_blob(std::ostream& out, const observer::Blob& b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, ",%.3f,%.3f,%d,%.1f", b.valid ? b.centroid_px.x : 0.0,
                b.valid ? b.centroid_px.y : 0.0, b.valid ? 1 : 0, b.area_px);
  out << buf;
}

int run(const Args& a) {
  const observer::ObserverConfig config = thresholds(a);
  observer::Detector detector(config);
  auto source = observe::FrameSource::open(a.input, a.fps);

  std::ofstream file;
  if (!a.csv.empty()) {
    file.open(a.csv);
    if (!file) throw std::runtime_error(a.csv + ": cannot write");
  }
  std::ostream& out = a.csv.empty() ? std::cout : file;
  write_header(out, config);
  if (!a.overlay_dir.empty()) std::filesystem::create_directories(a.overlay_dir);

  // Robots read the points over UDP; stamps are on this program's monotonic clock.
  const auto t0 = std::chrono::steady_clock::now();
  const net::Clock clock = [t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::unique_ptr<net::ObserverPublisher> publisher;
  if (!a.publish.empty()) {
    std::vector<net::Endpoint> to;
    for (const std::string& p : a.publish) to.push_back(net::parse_endpoint(p));
    publisher.reset(new net::ObserverPublisher(to, net::load_key_file(a.key), clock));
  }

  cv::VideoWriter video;
  cv::Mat frame;
  double t = 0.0;
  long n = 0, markers_seen = 0;
  while ((a.max_frames < 0 || n < a.max_frames) && source->next(frame, t)) {
    const double captured_s = clock();
    const observer::Detections d = detector.detect(frame, static_cast<std::uint32_t>(n + 1), t);
    if (publisher) {
      ObserverPoints p = d.points();
      p.stamp_s = captured_s;
      publisher->publish(p);
    }
    char head[64];
    std::snprintf(head, sizeof head, "%ld,%.4f", n, t);
    out << head;
    write_blob(out, d.marker_a);
    write_blob(out, d.marker_b);
    write_blob(out, d.goal);
    out << "," << d.red_candidates;
    for (const auto& r : d.robots) write_blob(out, r.second);
    out << "\n";
    if (d.marker_a.valid && d.marker_b.valid) ++markers_seen;

    if (!a.overlay_video.empty() || !a.overlay_dir.empty()) {
      const cv::Mat over = observer::draw_overlay(frame, d);
      if (!a.overlay_video.empty()) {
        if (!video.isOpened() &&
            !video.open(a.overlay_video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), a.fps,
                        over.size()))
          throw std::runtime_error(a.overlay_video + ": cannot write the overlay video");
        video.write(over);
      }
      if (!a.overlay_dir.empty()) {
        char name[48];
        std::snprintf(name, sizeof name, "/overlay_%06ld.png", n);
        if (!cv::imwrite(a.overlay_dir + name, over))
          throw std::runtime_error(a.overlay_dir + name + ": cannot write");
      }
    }
    ++n;
  }
  if (!out)
    throw std::runtime_error((a.csv.empty() ? std::string("stdout") : a.csv) + ": write failed");
  std::cerr << "coop-observe: " << source->describe() << ": " << n << " frames, both markers in "
            << markers_seen << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);  // our errors say it
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::cerr << "coop-observe: " << e.what() << "\n";
    return 1;
  }
}
