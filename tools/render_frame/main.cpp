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
#include "coop_tool.hpp"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: coop-render-frame SCENARIO.yaml --out FRAME.png [--eye ROBOT_INDEX]\n"
               "         [--no-lens] [--no-noise] [--checkerboard] [--set key=value]...\n"
               "Renders the initial scene from the Observer's camera, or from a robot's eye\n"
               "(--eye, 0-based index in the scenario's robot list).\n%s",
               coop::tool::kExitCodesHelp);
}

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

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out_path;
  int eye = -1;
  bool lens = true, noise = true, board = false;
  std::vector<coop::sim::Override> overrides;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--out")
        out_path = next();
      else if (a == "--eye")
        eye = std::stoi(next());
      else if (a == "--no-lens")
        lens = false;
      else if (a == "--no-noise")
        noise = false;
      else if (a == "--checkerboard")
        board = true;
      else if (a == "--set")
        overrides.push_back(coop::sim::parse_override(next()));
      else if (a == "-h" || a == "--help") {
        usage();
        return 0;
      } else if (a == "--version") {
        std::printf("%s\n", coop::tool::version_line("coop-render-frame").c_str());
        return 0;
      } else if (!a.empty() && a[0] == '-')
        throw std::invalid_argument("unknown option " + a);
      else
        scenario_path = a;
    }
    if (scenario_path.empty() || out_path.empty()) {
      usage();
      return 2;
    }
    const coop::sim::Scenario sc = coop::sim::load_scenario(scenario_path, overrides);
    const coop::sim::WorldSnapshot snap = initial_snapshot(sc);
    coop::sim::render::RenderContext context;
    coop::sim::render::SceneRenderer renderer(context, sc);
    if (board) {
      coop::sim::render::Checkerboard b;
      b.pose = coop::sim::Pose2{0.5 * sc.arena.width_m, 0.5 * sc.arena.length_m, 0.0};
      renderer.add_checkerboard(b);
    }
    cv::Mat bgr;
    if (eye >= 0) {
      if (eye >= static_cast<int>(snap.robots.size()))
        throw std::invalid_argument("--eye " + std::to_string(eye) + ": the scenario has " +
                                    std::to_string(snap.robots.size()) + " robots");
      coop::ImageRgb img = renderer.render_eye(snap, eye);
      cv::Mat rgb(img.height_px, img.width_px, CV_8UC3, img.rgb.data());
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    } else {
      coop::sim::render::OverheadOptions opt;
      opt.lens = lens;
      opt.noise = noise;
      bgr = renderer.render_overhead(snap, opt);
    }
    if (!cv::imwrite(out_path, bgr)) throw std::runtime_error("cannot write " + out_path);
    return 0;
  } catch (const coop::sim::ScenarioError& e) {
    std::fprintf(stderr, "coop-render-frame: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coop-render-frame: %s\n", e.what());
    return 1;
  }
}
