// What grip_demo, train_grip and grip_experiment share: the task's parameters on the simulated
// robot, its turntable training and operator (sim::turntable_views, sim::operator_selection) as
// the task is set, and the grip-training session rated by the rating oracle. Only these programs
// include it.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "activesense/activesense.hpp"
#include "activesense/core/yaml_file.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/object_catalogue.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/sim/rating_oracle.hpp"
#include "activesense/sim/turntable_training.hpp"
#include "program.hpp"

namespace demo {

namespace as = activesense;
using namespace std::chrono_literals;

// The classifier's training views on the simulator's turntable, at the task's classification
// distance and focal length: every object of the world's catalogue, each as its class.
inline std::vector<as::classify::TrainingView> turntable_views(const as::sim::WorldParameters& world_parameters,
                                                               const as::task::GrippingTaskParameters& task,
                                                               int step_deg = 10) {
  as::sim::TurntableTraining training;
  training.distance_m = task.classification_distance_m;
  training.focal_px = task.classifier_focal_px;
  training.step_deg = step_deg;
  training.objects = as::sim::object_catalogue();
  return as::sim::turntable_views(world_parameters, training);
}

// The operator, zooming as the task will (zoom planning, or the task's fixed focal length), and
// marking a region of the size of the task's templates.
// `ideal_click`: the operator clicks without error (the world's other parts stay as they are).
inline as::sim::OperatorParameters operator_parameters(const as::task::GrippingTaskParameters& parameters,
                                                       bool ideal_click = false) {
  as::sim::OperatorParameters o;
  if (ideal_click) o.click_position_sd_px = o.click_size_sd = 0.0;
  if (!parameters.vision.zoom_planning) o.focal_px = parameters.vision.fixed_focal_px;
  o.template_footprint_m = parameters.vision.template_footprint_m;
  o.min_region_px = parameters.vision.min_template_px;
  o.max_region_px = parameters.vision.tracking.template_px;
  return o;
}

inline as::task::TargetSelector operator_selection(as::sim::SimRobot& robot,
                                                   const as::task::GrippingTaskParameters& parameters,
                                                   bool ideal_click = false) {
  return as::sim::operator_selection(robot, operator_parameters(parameters, ideal_click));
}

// The help of the programs' `--processing-s` (sim::RobotParameters::processing_s).
inline constexpr const char* processing_help =
    "the task computer's time per frame: its commands act that much later, frames meanwhile are dropped "
    "(0.16: the paper's 6 estimates per second)";

// The parts of the simulated world a program makes ideal (`--ideal
// head,lens,time,light,operator,judge,bodies`), to tell what the world costs from what the method does
// (docs/sim.md): the head's and lenses' calibration error, the task computer's processing time and
// the exposure's motion blur, the room's light and the auto-exposure, the operator's click error,
// the judge's noise, biases and wrong ratings, the robot's bodies (the gripper in view, the
// stand and object in the way).
struct IdealParts {
  bool head = false, lens = false, time = false, light = false, click = false, judge = false, bodies = false;

  static constexpr const char* help =
      "parts of the world made ideal: head and lens (no calibration error), time (lock-step: no processing time, "
      "no motion blur), light (a headlight on each camera and a fixed exposure instead of the room's lamps and "
      "window, shadows, highlights and auto-exposure), operator (no click error), judge (the oracle without noise, "
      "biases or wrong ratings), bodies (no gripper in the images, no collisions with the stand or object)";
  static std::vector<std::string> names() { return {"head", "lens", "time", "light", "operator", "judge", "bodies"}; }

  static IdealParts from(const std::vector<std::string>& parts) {
    const auto has = [&](const char* part) { return std::find(parts.begin(), parts.end(), part) != parts.end(); };
    return {has("head"), has("lens"), has("time"), has("light"), has("operator"), has("judge"), has("bodies")};
  }
  void apply(as::sim::WorldParameters& world) const {
    if (head) world.head_error = as::sim::HeadCalibrationError::ideal();
    if (lens) world.lens_error = as::sim::LensCalibrationError::ideal();
    if (bodies) world.body = as::sim::BodyParameters::ideal();
    if (light) {
      world.lighting = as::sim::LightingParameters::headlight();
      world.render.auto_exposure = as::sim::AutoExposure::fixed();
    }
    if (time) {
      world.robot.processing_s = 0.0;
      world.render.exposure_s = 0.0;
    }
  }
  as::sim::RatingOracleParameters judge_parameters() const {
    return judge ? as::sim::RatingOracleParameters::ideal() : as::sim::RatingOracleParameters{};
  }
};

// Our additions beyond the paper's method that a program can switch off (`--without ...`; `all`
// switches off every one of these: the paper's method but for the additions without a switch
// here, such as the re-take after one-camera frames and the lens-speed limit), for the ablations;
// docs/paper_map.md lists them with their parameters.
struct Without {
  bool align = false, confirm = false, height = false, turn = false, recentre = false, refresh = false,
       search = false, shading = false, texture = false, visibility = false, templates = false, locate = false,
       undistort = false, head_follow = false;

  static constexpr const char* help =
      "our additions switched off (all: every one of these): align (the classifier's search over small shifts and "
      "scales of its region), confirm (relocations confirmed by the right image), "
      "height (relocations at the selected height), turn (the circle's recentring with the turned surface point), "
      "recentre (the templates re-taken while circling), refresh "
      "(templates re-taken when their match drops), search (the classification searched over shifts), shading "
      "(the classifier's features normalised against shading), texture (the zoom's texture limit), visibility "
      "(the zoom's visibility floor), templates (the templates sized to cover the footprint), locate (the locate phase "
      "after circling), undistort (the trackers' positions undistorted by the lens calibration before the filter), "
      "head_follow (a run fails when a head joint stands off its commanded goal: a stuck joint or encoder)";
  static std::vector<std::string> names() {
    return {"all",     "align",  "confirm", "height",  "turn",       "recentre",  "refresh",
            "search",  "shading", "texture", "visibility", "templates", "locate", "undistort", "head_follow"};
  }

  static Without from(const std::vector<std::string>& parts) {
    const auto has = [&](const char* part) {
      return std::find(parts.begin(), parts.end(), part) != parts.end() ||
             std::find(parts.begin(), parts.end(), "all") != parts.end();
    };
    return {has("align"),   has("confirm"), has("height"),  has("turn"),       has("recentre"),  has("refresh"),
            has("search"),  has("shading"), has("texture"), has("visibility"), has("templates"), has("locate"),
            has("undistort"), has("head_follow")};
  }
  // The classifier's parameters: the paper's features with `shading`, no alignment search with
  // `align`.
  as::classify::WaveletClassifierParameters classifier() const {
    as::classify::WaveletClassifierParameters p;
    if (shading) p.normalise_shading = false;
    if (align) p.alignment = as::classify::AlignmentSearch::none();
    return p;
  }
  void apply(as::task::GrippingTaskParameters& p) const {
    if (confirm) p.confirm_relocation = false;
    if (height) {
      p.keep_selected_height = false;
      p.pose_search.reach_y_px = as::task::PoseSearchParameters{}.reach_y_px;  // the drifted height searched too
    }
    if (turn) p.turn_with_object = false;
    if (recentre) p.recentre_while_circling = false;
    if (refresh) p.vision.tracking.refresh_zncc = -1.0f;  // a correlation is never below -1
    if (search) p.pose_search = {0, 0, 1};
    if (align) p.pose_search.fine_step_px = 3;  // the steps of before the classifier searched alignments
    if (texture) p.vision.texture_limit = false;
    if (visibility) p.vision.planner.min_visibility = 0.0;
    if (templates) p.vision.fit_templates = false;
    if (locate) p.locate_after_circling = false;
    if (undistort) p.vision.tracking.undistort = false;
    if (head_follow) p.head_follow.stall_s = 0.0;
  }
};

// The classifier `without` asks for (Without::classifier()), trained on the
// turntable views; returns their number.
inline std::size_t train_classifier(as::classify::WaveletPoseClassifier& classifier,
                                    const as::sim::WorldParameters& world_parameters,
                                    const as::task::GrippingTaskParameters& task, const Without& without) {
  const auto views = turntable_views(world_parameters, task);
  classifier = as::classify::WaveletPoseClassifier(without.classifier());
  classifier.train(views);
  return views.size();
}

// The options of the simulated world and the task that grip_demo, train_grip and grip_experiment
// share: the object (--object, or with `several_objects` --objects, by default the whole
// catalogue), --processing-s, --ideal and --without. `--ideal time` (lock-step, no processing
// time) with `--processing-s` contradict each other: a usage error, not one silently overriding
// the other.
struct WorldOptions {
  double processing_s = as::sim::RobotParameters{}.processing_s;
  std::vector<std::string> object_names{"bottle"}, ideal_names, without_names;
  /// A grip-training session whose trial fails (the target lost, the object knocked over, a
  /// phase timed out) starts again (the experimenter puts the object back and selects it anew)
  /// up to this many times; 0: the session ends there.
  int training_restarts = 10;

  /// Adds the options to `app`; the lifetime of *this must span app.parse().
  void add_to(CLI::App& app, bool several_objects = false) {
    if (several_objects) {
      object_names = as::sim::object_names();
      app.add_option("--objects", object_names, "the objects on the stand, one per series in turn")
          ->delimiter(',')
          ->check(CLI::IsMember(as::sim::object_names()));
    } else {
      app.add_option("--object", object_names[0], "the object on the stand")->check(CLI::IsMember(as::sim::object_names()));
    }
    CLI::Option* processing =
        app.add_option("--processing-s", processing_s, processing_help)->check(CLI::Range(0.0, 5.0));
    app.add_option("--ideal", ideal_names, IdealParts::help)->delimiter(',')->check(CLI::IsMember(IdealParts::names()));
    app.add_option("--without", without_names, Without::help)->delimiter(',')->check(CLI::IsMember(Without::names()));
    app.add_option("--training-restarts", training_restarts,
                   "a grip-training session whose trial fails (the target lost, the object knocked over, a phase "
                   "timed out) starts again from the start, the object back on its stand and selected anew, up to "
                   "this many times (0: it ends there)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1000));
    app.callback([this, processing] {
      if (ideal().time && processing->count() > 0) {
        throw CLI::ValidationError("--processing-s", "cannot be given with --ideal time (lock-step: no processing time)");
      }
      for (std::size_t i = 0; i < object_names.size(); ++i) {
        if (std::find(object_names.begin(), object_names.begin() + std::ptrdiff_t(i), object_names[i]) !=
            object_names.begin() + std::ptrdiff_t(i)) {
          throw CLI::ValidationError("--objects", "names " + object_names[i] + " twice");
        }
      }
    });
  }
  IdealParts ideal() const { return IdealParts::from(ideal_names); }
  Without without() const { return Without::from(without_names); }
  /// The objects named, in the order given.
  std::vector<as::sim::ObjectParameters> objects() const {
    std::vector<as::sim::ObjectParameters> out;
    for (const auto& name : object_names) out.push_back(as::sim::object_named(name));
    return out;
  }
  /// The (first) object, the processing time, then the ideal parts, applied to `world`.
  void apply(as::sim::WorldParameters& world) const {
    world.object = as::sim::object_named(object_names.front());
    world.robot.processing_s = processing_s;
    ideal().apply(world);
  }
};

// The robot's devices for the task.
inline as::task::TaskDevices devices(as::sim::SimRobot& robot) {
  return {robot.rig(), robot.base(), robot.gripper()};
}

inline as::task::GrippingTaskParameters task_parameters(const as::sim::WorldParameters& world,
                                                        const Without& without = {}) {
  as::task::GrippingTaskParameters p;
  p.head_in_base_m = world.robot.head_in_base_m;
  without.apply(p);
  return p;
}

// A training session's rated trials (each with the class the robot classified) and, when it
// stopped before its last trial, why.
struct TrainingRun {
  std::vector<as::grip::GripStep<double>> trials;
  std::string stopped;  // empty: every trial was rated
  int restarts = 0;     // how often the session started again after a failed trial
};

// Section 3.1: the robot in front of the world's object classifies it, moves around it by a
// random amount, and the judge (the rating oracle, one session's) rates the result; `trials`
// times. A trial that loses the target (or fails otherwise: the circle timed out, the object
// knocked over) is not rated; the session then starts again, up to `restarts` times, as an
// experimenter would: the same robot from the same start, the object back on its stand, the
// target selected anew, the judge the same, the exploration from a seed of the attempt's. Not
// after a failure before the first random movement, which the same world would repeat.
// `stopped` says why the last attempt ended early.
inline TrainingRun train_grip_trials(
    const as::sim::WorldParameters& world_parameters, const as::classify::PoseClassifier& classifier, int trials,
    std::uint64_t seed, bool verbose, bool trace = false, const as::sim::RatingOracleParameters& judge_parameters = {},
    bool ideal_click = false, const Without& without = {}, int restarts = 0) {
  as::sim::WorldParameters p = world_parameters;
  p.seed = seed;
  p.robot_start = {-1.5, 0.0, 0.0};
  auto parameters = task_parameters(p, without);
  parameters.phase_timeout_s = 120.0;
  std::mt19937_64 judge_rng(seed + 7);
  const as::sim::RatingOracle oracle(judge_parameters, judge_rng);
  TrainingRun run;
  for (int attempt = 0; attempt <= restarts && int(run.trials.size()) < trials; ++attempt) {
    // The same robot and world (the calibration errors and noise drawn from the seed); each
    // attempt's exploration from a seed of its own.
    as::sim::SimRobot robot(p);
    const as::task::GrippingTask* running = nullptr;
    const std::size_t before = run.trials.size();
    const as::task::Judge judge = [&](int) {
      const int rating = oracle.rate(robot.world(), judge_rng);
      if (verbose) {
        const auto& r = running->report();
        std::printf("  trial %2zu: classified pose %5.1f deg, moved for %6.1f deg: planned pose %5.1f, true %5.1f deg; "
                    "rating %d (class %d)\n",
                    before + r.training.size() + 1, as::core::rad_to_deg(r.classified_pose_rad),
                    as::core::rad_to_deg(as::core::wrap_pi(r.planned_action_rad)),
                    as::core::rad_to_deg(as::core::wrap_two_pi(r.classified_pose_rad + r.planned_action_rad)),
                    as::core::rad_to_deg(robot.world().truth().gripper_pose_rad), rating, r.object_class);
      }
      return as::task::JudgeAnswer::rated(rating);
    };
    as::task::GrippingTask task(devices(robot), classifier,
                                as::task::TrainingSession(trials - int(before), judge, seed + 104729 * std::uint64_t(attempt)),
                                operator_selection(robot, parameters, ideal_click), parameters);
    running = &task;
    if (trace) {
      task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) {
        const auto t = robot.world().truth();
        // The estimated axis (tracked surface point plus the nominal radius) against the true one.
        const Eigen::Vector3d axis = as::task::axis_behind(r.position, parameters.object_radius_m);
        const Eigen::Vector3d e = 1000.0 * (axis - t.object_in_head);
        std::printf("%6.2f %-12s %-8s d %.3f (true %.3f) fL %.0f fR %.0f axis err (%.0f,%.0f,%.0f) mm L(%.1f,%.1f)%d "
                    "R(%.1f,%.1f)%d%s\n",
                    r.stamp.seconds(), as::task::to_string(r.phase), as::task::to_string(r.target), r.distance_m,
                    std::hypot(t.object_in_head.x(), t.object_in_head.y()), r.focal_left_px, r.focal_right_px, e.x(),
                    e.y(), e.z(), r.image_position[0].x(), r.image_position[0].y(), int(r.tracking[0]),
                    r.image_position[1].x(), r.image_position[1].y(), int(r.tracking[1]),
                    r.relocated ? " relocated" : "");
      };
    }
    const auto& report = task.run();
    run.trials.insert(run.trials.end(), report.training.begin(), report.training.end());
    run.stopped = report.success ? "" : report.failure_message();
    run.restarts = attempt;
    // An attempt that failed before its first random movement fails the same way again (the
    // world and the selection are the attempt's before): no restart helps.
    const bool explored = std::any_of(report.phases.begin(), report.phases.end(),
                                      [](const as::task::PhaseSpan& span) { return span.phase == as::task::Phase::explore; });
    if (verbose && !report.success) {
      std::printf("  training stopped early: %s%s\n", report.failure_message().c_str(),
                  robot.world().truth().knocked_over ? " (the robot knocked the object off its stand)" : "");
      if (explored && attempt < restarts && int(run.trials.size()) < trials) {
        std::printf("  the session starts again (%d of %d restarts)\n", attempt + 1, restarts);
      }
    }
    if (!explored) break;
  }
  return run;
}

// The learner of train_grip_trials() on the world's object; throws std::runtime_error when no
// trial was rated.
inline as::grip::MonteCarloLearner<double> train_grip(const as::sim::WorldParameters& world_parameters,
                                                      const as::classify::PoseClassifier& classifier, int trials,
                                                      std::uint64_t seed, bool verbose, bool trace = false,
                                                      const as::sim::RatingOracleParameters& judge_parameters = {},
                                                      bool ideal_click = false, const Without& without = {},
                                                      int restarts = 0) {
  const TrainingRun run = train_grip_trials(world_parameters, classifier, trials, seed, verbose, trace, judge_parameters,
                                            ideal_click, without, restarts);
  if (run.trials.empty()) throw std::runtime_error("grip training failed: " + run.stopped);
  return as::grip::learn_from_trials(run.trials);
}

// f(k) for every k in [0, n), on up to `threads` threads taking the next k as they finish; the
// first exception f throws is rethrown here once every thread has stopped (the others take no
// new k after it).
template <typename F>
void parallel_for(std::size_t n, int threads, F&& f) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto worker = [&] {
    for (std::size_t k = next++; k < n; k = next++) {
      try {
        f(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, std::min(threads, int(n))); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

// One training session of `trials` per object of `objects` (the k-th from seed + 1000 k, the
// first as train_grip's), in parallel on up to `threads` threads, and the learner of all their
// trials: a planner for every class. Prints each session's rated trials and why it stopped
// early; a class without rated trials has no planner (its runs fail with no samples). Throws
// std::runtime_error when no session rated a trial.
inline as::grip::MonteCarloLearner<double> train_grip_objects(
    const as::sim::WorldParameters& world_parameters, const std::vector<as::sim::ObjectParameters>& objects,
    const as::classify::PoseClassifier& classifier, int trials, std::uint64_t seed, int threads,
    const as::sim::RatingOracleParameters& judge_parameters = {}, bool ideal_click = false,
    const Without& without = {}, int restarts = 0) {
  std::vector<TrainingRun> sessions(objects.size());
  parallel_for(objects.size(), threads, [&](std::size_t k) {
    as::sim::WorldParameters p = world_parameters;
    p.object = objects[k];
    sessions[k] = train_grip_trials(p, classifier, trials, seed + 1000 * k, false, false, judge_parameters,
                                    ideal_click, without, restarts);
  });
  std::vector<as::grip::GripStep<double>> all;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const auto& session = sessions[k];
    std::printf("grip training on the %s: %zu of %d trials rated, %d restart%s%s%s\n", objects[k].name.c_str(),
                session.trials.size(), trials, session.restarts, session.restarts == 1 ? "" : "s",
                session.stopped.empty() ? "" : "; the last stopped: ", session.stopped.c_str());
    all.insert(all.end(), session.trials.begin(), session.trials.end());
  }
  if (all.empty()) throw std::runtime_error("grip training failed: no session rated a trial");
  return as::grip::learn_from_trials(all);
}

// The trained models of a `--models` folder: the classifier (classifier.yml), the grip planner's
// rated trials (grip_samples.txt), and what they were trained with (training.yml: the settings
// that change the training, and the software version). Models trained with other settings or
// unknown ones (a folder without training.yml) are never used for a run they were not made for:
// they are trained again and replace the folder's files, with a message that says why.
struct TrainedModels {
  as::classify::WaveletPoseClassifier classifier;
  as::grip::MonteCarloLearner<double> learner;
};

using TrainingSettings = std::map<std::string, std::string>;

/// What changes the training of the models for `world` (its seed, the objects the grip planner
/// was trained on, the object's yaw, the processing time and exposure, the calibration errors and
/// judge made ideal, our additions switched off) with `trials` rated trials from `training_seed`; `classifier`: "turntable"
/// (trained on the sim's turntable) or the file it was loaded from.
inline TrainingSettings training_settings(const as::sim::WorldParameters& world, int trials,
                                          std::uint64_t training_seed, const WorldOptions& options,
                                          const std::string& classifier = "turntable") {
  const auto joined = [](std::vector<std::string> names) {
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    std::string text;
    for (const auto& name : names) text += (text.empty() ? "" : ",") + name;
    return text;
  };
  std::string objects;  // in their order: the k-th object's session is seeded by its place
  for (const auto& name : options.object_names) objects += (objects.empty() ? "" : ",") + name;
  return {{"classifier", classifier},
          {"world_seed", std::to_string(world.seed)},
          {"training_seed", std::to_string(training_seed)},
          {"trials", std::to_string(trials)},
          {"objects", objects},
          {"object_yaw_rad", as::core::yaml_number(world.object_pose.yaw_rad)},
          {"processing_s", as::core::yaml_number(world.robot.processing_s)},
          {"exposure_s", as::core::yaml_number(world.render.exposure_s)},
          {"ideal", joined(options.ideal_names)},
          {"without", joined(options.without_names)},
          {"training_restarts", std::to_string(options.training_restarts)},
          {"software_version", program::version_text()}};
}

/// The differences of `found` from `wanted`, as "trials 30, not 12; ..."; empty when they agree.
inline std::string settings_difference(const TrainingSettings& found, const TrainingSettings& wanted) {
  std::string result;
  for (const auto& [key, value] : wanted) {
    const auto it = found.find(key);
    const std::string difference =
        it == found.end() ? key + " not recorded"
        : it->second != value ? key + " " + (it->second.empty() ? "none" : it->second) + ", not " +
                                    (value.empty() ? "none" : value)
                              : "";
    if (!difference.empty()) result += (result.empty() ? "" : "; ") + difference;
  }
  return result;
}

/// The models in `folder` when they were trained with `settings`; nothing (and a message that
/// says why) when the folder has none, or models trained with other or unknown settings. A file
/// of the folder that cannot be read (training.yml, a model) is a core::ParseError naming it.
inline std::optional<TrainedModels> find_trained(const std::string& folder, const TrainingSettings& settings) {
  namespace fs = std::filesystem;
  const std::string classifier_file = folder + "/classifier.yml", samples_file = folder + "/grip_samples.txt",
                    settings_file = folder + "/training.yml";
  if (folder.empty()) return std::nullopt;
  const bool have_models = fs::exists(classifier_file) && fs::exists(samples_file);
  std::string difference = "no training.yml: the settings they were trained with are unknown";
  if (fs::exists(settings_file)) {
    const TrainingSettings found = as::core::read_yaml_file(settings_file, [&](const YAML::Node& root) {
      return as::core::FileKey{settings_file, ""}.string_map(root, "settings");
    });
    difference = settings_difference(found, settings);
  }
  if (!have_models) {
    if (fs::exists(classifier_file) || fs::exists(samples_file)) {
      std::printf("models: %s holds one of classifier.yml and grip_samples.txt, not both: training again\n",
                  folder.c_str());
    }
    return std::nullopt;
  }
  if (!difference.empty()) {
    std::printf("models: %s were trained with other settings (%s): training again\n", folder.c_str(),
                difference.c_str());
    return std::nullopt;
  }
  TrainedModels models;
  models.classifier.load(classifier_file);
  models.learner = as::grip::load_learner<double>(samples_file);
  std::printf("models: loaded %s and %s (%zu rated trials)\n", classifier_file.c_str(), samples_file.c_str(),
              models.learner.episodes().size());
  return models;
}

/// Saves `models` and the `settings` they were trained with into `folder` (created if missing).
inline void save_trained(const std::string& folder, const TrainingSettings& settings, const TrainedModels& models) {
  std::filesystem::create_directories(folder);
  std::filesystem::remove(folder + "/training.yml");  // no old settings beside half-written models
  models.classifier.save(folder + "/classifier.yml");
  as::grip::save_learner(models.learner, folder + "/grip_samples.txt");
  YAML::Emitter out;
  as::core::emit_string_map(out, settings);
  as::core::write_yaml_file(folder + "/training.yml", out);
}

/// The models of find_trained(folder, settings), else train_classifier(classifier) and
/// train_learner(classifier), saved into `folder` with the settings (`folder` empty: not saved).
template <typename TrainClassifier, typename TrainLearner>
TrainedModels load_or_train(const std::string& folder, const TrainingSettings& settings,
                            TrainClassifier&& train_classifier, TrainLearner&& train_learner) {
  if (auto found = find_trained(folder, settings)) return std::move(*found);
  TrainedModels models;
  train_classifier(models.classifier);
  models.learner = train_learner(models.classifier);
  if (!folder.empty()) save_trained(folder, settings, models);
  return models;
}
}  // namespace demo
