// coop-render-frame scenario.yaml --out frame.png [--eye N] [--no-lens] [--no-noise]
//                   [--set key=value]... [--checkerboard]
// Renders the scenario's initial scene (box, goal and robots at their configured poses).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop_args.hpp"
#include "coop_tool.hpp"

namespace {

const char* kUsage =
    "usage: coop-render-frame SCENARIO.yaml --out FRAME.png [--eye ROBOT_INDEX]\n"
    "         [--no-lens] [--no-noise] [--checkerboard] [--set key=value]...\n"
    "Renders the initial scene from the Observer's camera, or from a robot's eye\n"
    "(--eye, 0-based index in the scenario's robot list).\n";

coop::sim::WorldSnapshot initial_snapshot(const coop::sim::Scenario& sc) {
  coop::sim::WorldSnapshot snap;
  snap.box.pose = sc.box.pose;
  snap.goal = sc.goal.pose;
  for (const auto& r : sc.robots) {
    coop::sim::RobotSnapshot rs;
    rs.id = r.id;
    rs.pose = r.pose;
    rs.top_led = r.top_led;
    snap.robots.push_back(rs);
  }
  return snap;
}

struct Options {
  std::string scenario_path, out_path;
  int eye = -1;
  bool lens = true, noise = true, board = false;
  std::vector<coop::sim::Override> overrides;
};

// Exits 0 for --help/--version.
Options parse(int argc, char** argv) {
  coop::tool::Args words(argc, argv);
  Options o;
  while (!words.done()) {
    const std::string a = words.next();
    coop::tool::exit_if_help_or_version(a, "coop-render-frame", kUsage);
    if (a == "--out")
      o.out_path = words.value(a);
    else if (a == "--eye")
      o.eye = static_cast<int>(coop::tool::parse_integer(a, words.value(a), 0, 64));
    else if (a == "--no-lens")
      o.lens = false;
    else if (a == "--no-noise")
      o.noise = false;
    else if (a == "--checkerboard")
      o.board = true;
    else if (a == "--set")
      o.overrides.push_back(coop::sim::parse_override(words.value(a)));
    else if (!a.empty() && a[0] == '-')
      throw coop::tool::UsageError("unknown option " + a);
    else
      o.scenario_path = a;
  }
  if (o.scenario_path.empty() || o.out_path.empty())
    throw coop::tool::UsageError("give SCENARIO.yaml and --out FRAME.png");
  return o;
}

cv::Mat render(const Options& o) {
  const coop::sim::Scenario sc = coop::sim::load_scenario(o.scenario_path, o.overrides);
  const coop::sim::WorldSnapshot snap = initial_snapshot(sc);
  coop::sim::render::RenderContext context;
  coop::sim::render::SceneRenderer renderer(context, sc);
  if (o.board) {
    coop::sim::render::Checkerboard b;
    b.pose = coop::sim::Pose2{0.5 * sc.arena.width_m, 0.5 * sc.arena.length_m, 0.0};
    renderer.add_checkerboard(b);
  }
  cv::Mat bgr;
  if (o.eye >= 0) {
    if (o.eye >= static_cast<int>(snap.robots.size()))
      throw coop::tool::UsageError("--eye " + std::to_string(o.eye) + ": the scenario has " +
                                   std::to_string(snap.robots.size()) + " robots");
    coop::ImageRgb img = renderer.render_eye(snap, o.eye);
    cv::Mat rgb(img.height_px, img.width_px, CV_8UC3, img.rgb.data());
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  } else {
    coop::sim::render::OverheadOptions opt;
    opt.lens = o.lens;
    opt.noise = o.noise;
    bgr = renderer.render_overhead(snap, opt);
  }
  return bgr;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    const cv::Mat bgr = render(o);
    if (!cv::imwrite(o.out_path, bgr)) throw std::runtime_error("cannot write " + o.out_path);
    return 0;
  } catch (const coop::tool::UsageError& e) {
    std::fprintf(stderr, "coop-render-frame: %s\n", e.what());
    std::fprintf(stderr, "%s", kUsage);
    return coop::tool::kExitUsage;
  } catch (const coop::sim::ScenarioError& e) {
    std::fprintf(stderr, "coop-render-frame: %s\n", e.what());
    return coop::tool::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coop-render-frame: %s\n", e.what());
    return coop::tool::kExitFailed;
  }
}
