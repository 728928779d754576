#include "coop/trial/trial.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "coop/behaviors/controller.hpp"
#include "coop/net/link.hpp"
#include "coop/observer/board.hpp"
#include "coop/observer/detector.hpp"
#include "coop/platform/sim/backend.hpp"
#include "coop/platform/sim/faulty_links.hpp"
#include "coop/sim/geometry.hpp"
#include "coop/sim/projected/projected_sensing.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/render/time_lapse.hpp"
#include "coop/sim/world.hpp"
#include "coop/trial/rng.hpp"
#include "coop/trial/stop.hpp"
#include "coop/trial/trial_metrics.hpp"
#include "loop_parts.hpp"

namespace coop::trial {

std::string scenario_label(const sim::Scenario& sc) {
  if (!sc.experiment.name.empty()) return sc.experiment.name;
  const std::string stem = std::filesystem::path(sc.source_file).stem().string();
  return stem.empty() ? std::string("scenario") : stem;
}

std::string trial_stem(const std::string& results_dir, const std::string& label, int trial) {
  return (std::filesystem::path(results_dir) / "trials" / safe_file_name(label) /
          ("trial_" + std::to_string(trial)))
      .string();
}

namespace {

void require_robots(const sim::Scenario& sc) {
  if (sc.robots.empty()) {
    throw std::runtime_error(sc.source_file +
                             ": robots: none given, and every experiment needs at least one robot");
  }
}

// What the trial's links carried, to count them.
struct LinkUse {
  std::uint64_t frames = 0;         ///< Observer frames published
  std::uint64_t control_ticks = 0;  ///< each robot publishes its flag once a tick
  net::LoopbackNetwork* network = nullptr;
  platform_sim::FaultyPeerNetwork* faulty_peers = nullptr;
  const std::vector<std::unique_ptr<platform_sim::FaultyObserverFeed>>* faulty_feeds = nullptr;
};

// Per-link counters, all robots summed. The in-process boards (no faults, no UDP) deliver every
// frame and flag; with faults or UDP the links count what they did (with faults the Observer's
// points are also repeated each control tick: sent counts the repeats, received the new ones).
void fill_link_counters(TrialRecord& rec, const sim::Scenario& sc,
                        const std::vector<Controller>& controllers, const LinkUse& use) {
  LinkCounts obs, peer;
  const std::uint64_t peers = sc.robots.size() - 1;
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const int id = sc.robots[i].id;
    if (use.network) {
      const net::LinkStats& f = use.network->observer_feed(id).stats();
      const net::NetPeerLink& l = use.network->peer_link(id);
      obs += LinkCounts{use.network->publisher().sent(), f.accepted, f.dropped(), 0};
      peer += LinkCounts{l.sent(), l.stats().accepted, l.stats().dropped(), 0};
    } else if (use.faulty_peers) {
      obs += (*use.faulty_feeds)[i]->counters();
      peer += use.faulty_peers->counters(id);
    } else {
      obs += LinkCounts{use.frames, use.frames, 0, 0};
      peer += LinkCounts{use.control_ticks * peers, use.control_ticks * peers, 0, 0};
    }
    for (const Transition& t : controllers[i].transitions())
      if (t.stimulus == std::string("observer stale")) ++obs.stale_stops;
    peer.stale_stops += static_cast<std::uint64_t>(controllers[i].peer_flags_expired());
  }
  rec.links_counted = true;
  rec.observer_link = obs;
  rec.peer_link = peer;
}

}  // namespace

TrialOutput run_trial(const sim::Scenario& scenario, const TrialOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  require_robots(scenario);
  const std::uint64_t seed =
      trial_seed(opt.base_seed.value_or(scenario.experiment.seed), opt.trial);
  const Placement placement = draw_placement(scenario, derive_seed(seed, kPlacement));
  sim::Scenario sc = apply_placement(scenario, placement);
  sc.floor = draw_floor(sc, placement, derive_seed(seed, kFloor));

  sim::World world(sc, derive_seed(seed, kWorld));
  const bool media = !opt.media_stem.empty();
  const bool projected_observer = sc.observer.mode == sim::SensingMode::kProjected;
  const bool projected_eye = sc.eye.mode == sim::SensingMode::kProjected;
  // The renderer (and its GL context) only when something is drawn.
  std::unique_ptr<sim::render::SceneRenderer> renderer;
  if (!projected_observer || !projected_eye || media)
    renderer = std::make_unique<sim::render::SceneRenderer>(render_context(), sc,
                                                            derive_seed(seed, kRender));
  const sim::render::CameraModel camera = sim::render::overhead_camera_model(sc.overhead);
  observer::Detector detector(sc.observer);
  std::unique_ptr<sim::projected::ProjectedObserver> projected;
  if (projected_observer)
    projected = std::make_unique<sim::projected::ProjectedObserver>(
        sc, camera, [&sc, &camera] { return marker_size_map(sc, camera); },
        derive_seed(seed, kRender));
  else
    detector.set_marker_sizes(marker_size_map(sc, camera));
  std::unique_ptr<sim::projected::ProjectedEye> eye_geometry;
  if (projected_eye) eye_geometry = std::make_unique<sim::projected::ProjectedEye>(sc);
  observer::ObserverBoard board;
  platform_sim::StatusBoard statuses;

  std::vector<int> ids;
  for (const sim::RobotConfig& rc : sc.robots) ids.push_back(rc.id);
  std::unique_ptr<net::LoopbackNetwork> network;
  if (sc.observer.use_network)
    network = std::make_unique<net::LoopbackNetwork>(ids, [&world] { return world.time_s(); });
  // Injected link faults: on the UDP readers, or on datagram versions of the in-process boards.
  // Without faults the boards are used as they are, so the trial's bytes do not change.
  std::unique_ptr<platform_sim::FaultyPeerNetwork> faulty_peers;
  std::vector<std::unique_ptr<platform_sim::FaultyObserverFeed>> faulty_feeds;
  if (sc.link.active()) {
    const std::uint64_t link_seed = derive_seed(seed, kLink);
    if (network) {
      network->set_faults(sc.link, link_seed);
    } else {
      faulty_peers =
          std::make_unique<platform_sim::FaultyPeerNetwork>(ids, sc.link, link_seed, world);
      FaultRng feeds(derive_seed(link_seed, 1));
      for (std::size_t i = 0; i < ids.size(); ++i)
        faulty_feeds.push_back(
            std::make_unique<platform_sim::FaultyObserverFeed>(sc.link, feeds.next(), world));
    }
  }

  // Robots: devices bound to the world; the Observer and peers through the board or UDP.
  std::vector<std::unique_ptr<platform_sim::SimPeerLink>> local_links;
  std::vector<std::unique_ptr<platform_sim::SimRobot>> robots;
  std::vector<Controller> controllers;
  TrialOutput out;
  const platform_sim::EyeRenderFn eye = [&renderer, &eye_geometry, &out](
                                            const sim::WorldSnapshot& snap, int i, ImageRgb& img) {
    const auto t0 = std::chrono::steady_clock::now();
    if (eye_geometry)
      eye_geometry->read(snap, i, img);
    else
      renderer->render_eye(snap, i, img);
    out.times.eye_render_s += seconds_since(t0);
  };
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const int id = sc.robots[i].id;
    ObserverFeed* feed = &board;
    PeerLink* link = nullptr;
    if (network) {
      feed = &network->observer_feed(id);
      link = &network->peer_link(id);
    } else if (faulty_peers) {
      feed = faulty_feeds[i].get();
      link = &faulty_peers->link(id);
    } else {
      local_links.push_back(std::make_unique<platform_sim::SimPeerLink>(statuses, world, id));
      link = local_links.back().get();
    }
    robots.push_back(
        std::make_unique<platform_sim::SimRobot>(world, static_cast<int>(i), eye, feed, link));
    controllers.emplace_back(sc.behavior, id, derive_seed(seed, kController + i),
                             placement.docked ? kDockedInitialState : BehaviorState::kSearch);
  }

  // Media for people.
  if (media)
    std::filesystem::create_directories(std::filesystem::path(opt.media_stem).parent_path());
  std::unique_ptr<sim::render::VideoRecorder> video;
  std::unique_ptr<sim::render::TimeLapse> timelapse;
  if (media && opt.timelapse) {
    timelapse = std::make_unique<sim::render::TimeLapse>();
    sim::render::OverheadOptions bg;
    bg.draw_box = bg.draw_robots = bg.noise = false;
    timelapse->set_background(renderer->render_overhead(world.snapshot(), bg));
  }
  double next_timelapse_s = 0.0;

  TrialRecord& rec = out.record;
  fill_record_start(rec, scenario, sc, opt.trial, seed, placement);

  StepSchedule control(sc.timing.physics_hz, sc.timing.control_hz);
  StepSchedule frames(sc.timing.physics_hz, sc.observer.rate_hz);
  cv::Mat frame;
  observer::Detections last;
  bool have_frame = false;
  FrameTally frames_seen;
  std::uint32_t seq = 0;
  std::uint64_t hash = 0;
  std::uint64_t frames_published = 0, control_ticks = 0;
  StopCheck stop;
  double last_progress_s = 0.0;
  ObserverPoints latest;  // the last frame's points, for the stop check
  // Physics is timed as the loop's remainder, without two clock reads in every step.
  const auto loop_start = std::chrono::steady_clock::now();
  std::uint64_t step = world.snapshot().step;

  for (;; ++step) {
    const double now = world.time_s();
    if (frames.due(step)) {
      const sim::WorldSnapshot snap = world.snapshot();
      auto t0 = std::chrono::steady_clock::now();
      // A whole frame only when a video or time-lapse frame is due.
      const bool want_frame = media && (opt.video || (timelapse && now + 1e-9 >= next_timelapse_s));
      if (projected) {
        if (want_frame) renderer->render_overhead(snap, frame);
        out.times.overhead_render_s += seconds_since(t0);
        t0 = std::chrono::steady_clock::now();
        last = projected->detect(snap, ++seq, now);
      } else {
        // Noise only where the detector reads (the same pixels as a whole noisy frame there).
        const sim::render::LazyOverheadFrame& lazy = renderer->render_overhead_lazy(snap);
        if (want_frame) lazy.whole(frame);
        out.times.overhead_render_s += seconds_since(t0);
        t0 = std::chrono::steady_clock::now();
        LazySource source(lazy);
        last = detector.detect(source, ++seq, now);
      }
      out.times.detect_s += seconds_since(t0);
      have_frame = true;
      latest = last.points();
      const ObserverPoints& pts = latest;
      board.publish(pts);
      if (network) network->publisher().publish(pts);
      for (auto& f : faulty_feeds) f->deliver(pts);
      ++frames_published;
      frames_seen.add(now, pts);
      out.trace.samples.push_back(sample_of(sc, snap, pts));
      hash = mix_hash(hash, world.state_hash());
      if (media && opt.video) {
        if (!video)
          video = std::make_unique<sim::render::VideoRecorder>(opt.media_stem + "_video.avi",
                                                               sc.observer.rate_hz, frame.size());
        video->write(opt.overlay ? observer::draw_overlay(frame, last) : frame);
      }
      if (timelapse && now + 1e-9 >= next_timelapse_s) {
        timelapse->add(frame, now);
        next_timelapse_s += opt.timelapse_interval_s;
      }
    }
    if (control.due(step)) {
      // Over a faulty link the Observer's latest points are state too: sent again every control
      // tick, so a frame is lost only if every copy is (readers drop the repeats by sequence).
      if (sc.link.active() && have_frame) {
        const ObserverPoints pts = last.points();
        for (auto& f : faulty_feeds) f->deliver(pts);
        if (network) network->publisher().publish(pts);
      }
      const auto t0 = std::chrono::steady_clock::now();
      const double eyes_before = out.times.eye_render_s;
      for (std::size_t i = 0; i < controllers.size(); ++i)
        controllers[i].tick(now, robots[i]->robot());
      ++control_ticks;
      out.times.control_s += seconds_since(t0) - (out.times.eye_render_s - eyes_before);
    }
    world.step();
    ++out.physics_steps;

    stop = check_stop(sc, world.snapshot(), have_frame ? &latest : nullptr);
    if (stop.stop) break;
    if (world.time_s() >= sc.experiment.time_limit_s) {
      stop.reason = "time limit";
      break;
    }
    if (opt.progress && world.time_s() - last_progress_s >= 10.0) {
      last_progress_s = world.time_s();
      opt.progress(last_progress_s);
    }
  }

  {
    const LoopTimes& t = out.times;
    out.times.physics_s =
        seconds_since(loop_start) - t.overhead_render_s - t.detect_s - t.eye_render_s - t.control_s;
  }

  // The final instant, so paths and metrics end where the trial ended.
  const sim::WorldSnapshot end = world.snapshot();
  if (projected) {
    if (media) renderer->render_overhead(end, frame);
    last = projected->detect(end, ++seq, end.time_s);
  } else {
    renderer->render_overhead(end, frame);
    last = detector.detect(frame, ++seq, end.time_s);
  }
  {
    out.trace.samples.push_back(sample_of(sc, end, last.points()));
    frames_seen.add(end.time_s, last.points());
    hash = mix_hash(hash, world.state_hash());
    if (timelapse) timelapse->add(frame, end.time_s);
  }

  rec.outcome = stop.stop ? Outcome::kSuccess : Outcome::kTimeout;
  fill_record_end(rec, sc, camera, out.trace, end, placement.box, stop, frames_seen);

  // Behaviour statistics, all robots pooled.
  double total = 0.0;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const Controller& c = controllers[i];
    for (int s = 0; s < kBehaviorStateCount && s < static_cast<int>(c.time_in_state_s().size());
         ++s) {
      rec.time_share[static_cast<std::size_t>(s)] +=
          c.time_in_state_s()[static_cast<std::size_t>(s)];
      total += c.time_in_state_s()[static_cast<std::size_t>(s)];
    }
    for (const Transition& t : c.transitions()) {
      out.transitions.push_back(RobotTransition{sc.robots[i].id, t});
      if (t.stimulus == "start") continue;  // the initial entry is not a transition
      rec.transitions_into[static_cast<std::size_t>(t.to)]++;
      rec.transitions_total++;
    }
    out.eye_frames += static_cast<int>(robots[i]->camera().frames_rendered());
  }
  if (total > 0)
    for (double& s : rec.time_share) s /= total;
  LinkUse use{frames_published, control_ticks, network.get(), faulty_peers.get(), &faulty_feeds};
  fill_link_counters(rec, sc, controllers, use);

  if (video) {
    video->close();
    out.media_files.push_back(opt.media_stem + "_video.avi");
  }
  if (timelapse) {
    timelapse->write_png(opt.media_stem + "_timelapse.png");
    out.media_files.push_back(opt.media_stem + "_timelapse.png");
  }
  if (media && opt.overlay) {
    const std::string path = opt.media_stem + "_overlay.png";
    if (!cv::imwrite(path, observer::draw_overlay(frame, last)))
      throw std::runtime_error(path + ": cannot write");
    out.media_files.push_back(path);
  }
  out.trajectory_hash = hash;
  rec.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

std::vector<std::string> save_trial(const TrialOutput& out, const std::string& stem) {
  std::filesystem::create_directories(std::filesystem::path(stem).parent_path());
  std::vector<std::string> files;
  write_trace_csv(out.trace, stem + "_trace.csv");
  files.push_back(stem + "_trace.csv");
  write_transitions_csv(out.transitions, stem + "_transitions.csv");
  files.push_back(stem + "_transitions.csv");
  for (const std::string& f : files) fsync_file(f);
  // The record last, atomically: its presence means the trial's files are complete, and a kill
  // at any moment leaves the whole record or none.
  const std::string path = stem + ".json";
  write_file_atomic(path, record_to_json(out.record) + '\n');
  files.push_back(path);
  return files;
}

}  // namespace coop::trial
