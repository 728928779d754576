#include "coop/trial/trial.hpp"

#include <chrono>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "coop/behaviors/controller.hpp"
#include "coop/platform_sim/backend.hpp"
#include "coop/sim/projected/projected_sensing.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/world.hpp"
#include "coop/trial/rng.hpp"
#include "coop/trial/stop.hpp"
#include "loop_parts.hpp"
#include "media_sink.hpp"
#include "overhead_observer.hpp"
#include "trial_links.hpp"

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

// The renderer (and so the GL context) only when something is drawn.
std::unique_ptr<sim::render::SceneRenderer> renderer_if_needed(const sim::Scenario& sc,
                                                               const TrialOptions& opt,
                                                               SharedRenderContext& context,
                                                               std::uint64_t seed) {
  const bool drawn = sc.experiment.observer.mode != sim::SensingMode::kProjected ||
                     sc.eye.mode != sim::SensingMode::kProjected || !opt.media_stem.empty();
  if (!drawn) return nullptr;
  return std::make_unique<sim::render::SceneRenderer>(context.get(), sc, seed);
}

const sim::Scenario& with_robots(const sim::Scenario& sc) {
  if (sc.robots.empty())
    throw std::runtime_error(sc.source_file +
                             ": robots: none given, and every experiment needs at least one robot");
  return sc;
}

}  // namespace

struct Trial::Impl {
  Impl(const sim::Scenario& scenario, const TrialOptions& opt, SharedRenderContext& context)
      : scenario(with_robots(scenario)),
        options(opt),
        placed(place_trial(scenario, opt.trial, opt.base_seed)),
        sc(placed.scenario),
        world(sc, derive_seed(placed.seed, kWorld)),
        renderer(renderer_if_needed(sc, opt, context, derive_seed(placed.seed, kRender))),
        overhead(sc, renderer.get(), derive_seed(placed.seed, kRender)),
        links(sc, world, derive_seed(placed.seed, kLink)) {
    if (sc.eye.mode == sim::SensingMode::kProjected)
      eye_geometry = std::make_unique<sim::projected::ProjectedEye>(sc);
    wire_robots();
    media = std::make_unique<MediaSink>(opt, sc.experiment.observer.rate_hz, renderer.get(),
                                        world.snapshot());
    fill_record_start(out.record, scenario, sc, opt.trial, placed.seed, placed.placement);
    step_index = world.snapshot().step;
  }

  // Robots: devices bound to the world; the Observer and peers through the links.
  void wire_robots() {
    const platform_sim::EyeRenderFn eye = [this](const sim::WorldSnapshot& snap, int i,
                                                 ImageRgb& img) {
      ScopedTimer timer(out.times.eye_render_s);
      if (eye_geometry)
        eye_geometry->read(snap, i, img);
      else
        renderer->render_eye(snap, i, img);
    };
    const BehaviorState initial =
        placed.placement.docked ? kDockedInitialState : BehaviorState::kSearch;
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      robots.push_back(std::make_unique<platform_sim::SimRobot>(world, static_cast<int>(i), eye,
                                                                links.feed(i), links.peer(i)));
      controllers.emplace_back(sc.behavior, sc.robots[i].id,
                               derive_seed(placed.seed, kController + i), initial);
    }
  }

  void observer_frame(double now) {
    const sim::WorldSnapshot snap = world.snapshot();
    last = overhead.detect(snap, ++seq, media->wants_frame(now), frame, out.times);
    have_frame = true;
    latest = last.points();
    // A failed Observer (experiment.observer_outage) publishes nothing; the trial still measures.
    if (!sc.experiment.observer_outage.covers(now)) links.publish_frame(latest);
    log.add(sc, snap, latest, world.state_hash());
    media->add_frame(frame, last, now);
  }

  void control_tick(double now) {
    const bool silent = sc.experiment.observer_outage.covers(now);
    links.control_tick(have_frame && !silent ? &latest : nullptr);
    const double eyes_before = out.times.eye_render_s;
    {
      ScopedTimer timer(out.times.control_s);
      for (std::size_t i = 0; i < controllers.size(); ++i) {
        // The eye's frame of this instant, drawn only if the controller's state looks.
        platform_sim::SimCamera& eye = robots[i]->camera();
        if (options.eager_eyes)
          eye.latest();
        else
          eye.take_due_frame();
        controllers[i].tick(now, robots[i]->robot());
      }
    }
    out.times.control_s -= out.times.eye_render_s - eyes_before;  // eyes are timed apart
  }

  bool step() {
    if (over) return false;
    if (!loop_started) {
      loop_start = std::chrono::steady_clock::now();
      loop_started = true;
    }
    const double now = world.time_s();
    if (frames_due.due(step_index)) observer_frame(now);
    if (control_due.due(step_index)) control_tick(now);
    world.step();
    ++out.physics_steps;
    ++step_index;
    if (trial_over(sc, world.snapshot(), have_frame ? &latest : nullptr, stop)) {
      end_loop();
      return false;
    }
    report_progress();
    return true;
  }

  void report_progress() {
    if (options.progress && world.time_s() - last_progress_s >= 10.0) {
      last_progress_s = world.time_s();
      options.progress(last_progress_s);
    }
  }

  // Physics is timed as the loop's remainder, without two clock reads in every step.
  void end_loop() {
    over = true;
    LoopTimes& t = out.times;
    const double loop_s = loop_started ? seconds_since(loop_start) : 0.0;
    t.physics_s = loop_s - t.overhead_render_s - t.detect_s - t.eye_render_s - t.control_s;
  }

  // The final instant, so paths and metrics end where the trial ended.
  void final_frame() {
    const sim::WorldSnapshot end = world.snapshot();
    last = overhead.detect_final(end, ++seq, media->active(), frame);
    log.add(sc, end, last.points(), world.state_hash());
    media->add_final_frame(frame, last, end.time_s);
    out.record.outcome = stop.stop ? Outcome::kSuccess : Outcome::kTimeout;
    fill_record_end(out.record, sc, overhead.camera(), log.trace, end, placed.placement.box, stop,
                    log.tally);
  }

  // Behaviour statistics, all robots pooled.
  void pool_behaviour_stats() {
    TrialRecord& rec = out.record;
    double total = 0.0;
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      const std::vector<double>& in_state = controllers[i].time_in_state_s();
      for (std::size_t s = 0; s < in_state.size() && s < rec.time_share.size(); ++s) {
        rec.time_share[s] += in_state[s];
        total += in_state[s];
      }
      for (const Transition& t : controllers[i].transitions()) {
        out.transitions.push_back(RobotTransition{sc.robots[i].id, t});
        if (t.stimulus == "start") continue;  // the initial entry is not a transition
        rec.transitions_into[static_cast<std::size_t>(t.to)]++;
        rec.transitions_total++;
      }
      out.eye_frames += static_cast<int>(robots[i]->camera().frames_taken());
      out.eye_frames_drawn += static_cast<int>(robots[i]->camera().frames_drawn());
      rec.pushes += controllers[i].pushes();
    }
    rec.pushes_counted = sc.behavior.push_vote_k > 0;
    if (total > 0)
      for (double& s : rec.time_share) s /= total;
  }

  TrialOutput finish() {
    if (finished) throw std::logic_error("Trial::finish: called twice");
    finished = true;
    if (!over) end_loop();
    final_frame();
    pool_behaviour_stats();
    links.fill_counters(out.record, controllers);
    out.media_files = media->close();
    out.trajectory_hash = log.hash;
    out.trace = std::move(log.trace);
    out.record.wall_time_s = seconds_since(wall_start);
    return std::move(out);
  }

  const std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  const sim::Scenario& scenario;
  TrialOptions options;
  PlacedTrial placed;
  const sim::Scenario& sc;  // the placed scenario
  sim::World world;
  std::unique_ptr<sim::render::SceneRenderer> renderer;
  OverheadObserver overhead;
  std::unique_ptr<sim::projected::ProjectedEye> eye_geometry;
  TrialLinks links;
  std::vector<std::unique_ptr<platform_sim::SimRobot>> robots;
  std::vector<Controller> controllers;
  std::unique_ptr<MediaSink> media;

  TrialOutput out;
  StepSchedule control_due{sc.timing.physics_hz, sc.timing.control_hz};
  StepSchedule frames_due{sc.timing.physics_hz, sc.experiment.observer.rate_hz};
  std::uint64_t step_index = 0;
  cv::Mat frame;
  observer::Detections last;
  ObserverPoints latest;  // the last frame's points, for the stop check and the links
  bool have_frame = false;
  std::uint32_t seq = 0;
  FrameLog log;
  StopCheck stop;
  double last_progress_s = 0.0;
  std::chrono::steady_clock::time_point loop_start;
  bool loop_started = false, over = false, finished = false;
};

Trial::Trial(const sim::Scenario& scenario, const TrialOptions& options,
             SharedRenderContext& context)
    : impl_(std::make_unique<Impl>(scenario, options, context)) {}

Trial::~Trial() = default;

bool Trial::step() {
  return impl_->step();
}

void Trial::run() {
  while (impl_->step()) {
  }
}

bool Trial::over() const {
  return impl_->over;
}

double Trial::time_s() const {
  return impl_->world.time_s();
}

sim::WorldSnapshot Trial::snapshot() const {
  return impl_->world.snapshot();
}

const sim::Scenario& Trial::placed_scenario() const {
  return impl_->sc;
}

const Controller& Trial::controller(std::size_t index) const {
  return impl_->controllers.at(index);
}

TrialOutput Trial::finish() {
  return impl_->finish();
}

TrialOutput run_trial(const sim::Scenario& scenario, const TrialOptions& options,
                      SharedRenderContext& context) {
  Trial trial(scenario, options, context);
  trial.run();
  return trial.finish();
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
