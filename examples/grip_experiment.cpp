// grip_experiment: the paper's section 3 repeated in the simulated world. 12 series of at least
// 10 gripping runs (a new random start position and orientation per series, the robot put back
// near that start for every run of the series, a random object rotation per run, the objects in
// turn per series); the first half of the series with a fixed (minimal) zoom, the second half
// with the zoom planning of eq. (5). A run that loses the target before classification is counted
// and repeated (the paper's protocol). Ground truth as the paper measured it: the distance during
// the pause after the robot has turned toward the target, the pose at classification, the grip
// angle and grip position at the moment the gripper closes; and the 3-D error at the true surface
// point. Prints our figures beside the paper's, with 95 % bootstrap intervals per arm and for the
// paper's claims, and writes them as JSON.
//
//   grip_experiment [--series 12] [--per-series 10] [--seed 1] [--threads N] [--trials 30]
//                   [--objects bottle,can,flask] [--models DIR] [--json FILE] [--out DIR]
//                   [--processing-s S] [--ideal head,lens,time,light,operator,judge,bodies]
//                   [--without confirm,height,...|all] [--shard I/N]
//                   [--design paired [--arms wide,fixed1500,...,footprint,entropy,planner]
//                    [--ablations] [--tuning-series K]] [--planning-sessions N]
//   grip_experiment --merge DIR... [--json FILE] [--out DIR]
//
// Runs are independent and seeded from (seed, series, run, attempt): the results are the same
// whatever the thread count, and whatever the shards: `--shard I/N --out DIR` runs every N-th
// case (series, run; in the paired design all its arms) from the I-th and keeps its runs (experiments.csv) and settings (study.yml) in
// DIR; `--merge DIR...` of all N shards' folders makes the same figures, JSON and experiments.csv
// as the unsharded run (but for the wall-clock times). scripts/slurm_experiment runs it on a
// cluster.
//
// The paired design is the study of issue #21: every case in every arm (`--arms`: fixed focal
// lengths, the fixed-footprint rule, eq. (5)/(16) alone, the planner with its constraints;
// `--ablations` adds the planner with each of our additions switched off, and all of them); the
// best fixed focal length is chosen on the first K series (`--tuning-series`) and compared with
// the planner on the others.
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include <CLI/CLI.hpp>
#include <opencv2/core/persistence.hpp>

#include "experiment_outcome.hpp"
#include "grip_common.hpp"
#include "program.hpp"

namespace as = activesense;
namespace fs = std::filesystem;
using as::task::Phase;

namespace {

using study::Experiment;
using study::not_measured;
using study::Outcome;

// SplitMix64: independent seeds from a tuple of small integers.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The start of series `s`: 2 to 3.5 m from the object, anywhere around it, turned up to 15
// degrees away from it (the robot first orients itself, the paper's step 2).
as::hw::Pose2 series_start(std::uint64_t seed, int series) {
  std::mt19937_64 rng(mix(seed * 1000 + std::uint64_t(series)));
  std::uniform_real_distribution<double> distance(2.0, 3.5), around(-as::core::pi<double>, as::core::pi<double>),
      turn(as::core::deg_to_rad(-15.0), as::core::deg_to_rad(15.0));
  const double d = distance(rng), a = around(rng);
  return {d * std::cos(a), d * std::sin(a), as::core::wrap_pi(a + as::core::pi<double>) + turn(rng)};
}

// How the arms share the runs. `paper`: the paper's protocol, the first half of the series with
// the fixed zoom, the second with zoom planning, each half the objects in turn (each arm its own
// starts). `paired`: every (series, run) run by both arms with the same start, object, yaw,
// noise seed and selection zoom (the operator zooms as for zoom planning), the series the
// objects in turn.
enum class Design { paper, paired };

// An arm of the study: how its lenses zoom, and which of our additions it switches off (besides
// the study's --without). Named `wide` (fixed at the lens's widest, the paper's "fixed minimal
// zoom level"), `fixedN` (fixed at N px), `footprint` (the fixed-footprint rule:
// ActiveVisionParameters::footprint_zoom), `entropy` (eq. (5)/(16) alone: the planner without
// our texture limit and visibility floor), `planner` (eq. (5)/(16) with them, the default) and
// `without-X` (the planner, our addition X switched off; X as --without, `all` too).
struct Arm {
  enum class Zoom { fixed, footprint, planner };
  std::string name;
  Zoom zoom = Zoom::planner;
  double focal_px = 0.0;  // fixed: the focal length (0: the lens's widest)
  std::vector<std::string> without;

  bool fixed() const { return zoom == Zoom::fixed; }
  bool ablation() const { return name.rfind("without-", 0) == 0; }

  // The arm of a name; none for a name that is none of the above.
  static std::optional<Arm> named(const std::string& name) {
    if (name == "wide") return Arm{name, Zoom::fixed, 0.0, {}};
    if (name == "footprint") return Arm{name, Zoom::footprint, 0.0, {}};
    if (name == "entropy") return Arm{name, Zoom::planner, 0.0, {"texture", "visibility"}};
    if (name == "planner") return Arm{name, Zoom::planner, 0.0, {}};
    if (name.rfind("fixed", 0) == 0 && name.size() > 5 && name.size() <= 10 && name[5] != '0' &&
        std::all_of(name.begin() + 5, name.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
      const double focal = std::stod(name.substr(5));
      if (focal >= 100.0 && focal <= 100000.0) return Arm{name, Zoom::fixed, focal, {}};
      return std::nullopt;
    }
    const std::string part = name.rfind("without-", 0) == 0 ? name.substr(8) : std::string();
    const auto parts = demo::Without::names();
    if (!part.empty() && std::find(parts.begin(), parts.end(), part) != parts.end()) {
      return Arm{name, Zoom::planner, 0.0, {part}};
    }
    return std::nullopt;
  }
  static constexpr const char* help =
      "the paired design's arms: wide (the widest focal length), fixedN (N px, e.g. fixed1500), footprint (the "
      "fixed-footprint rule), entropy (eq. (5)/(16) alone), planner (with our constraints), without-X (the planner "
      "with our addition X switched off)";
};

// Run `run` (attempt `attempt`) of series `series` in arm `arm` (the paper's design takes it from
// the series: its arms are wide, then planner).
Experiment make_experiment(std::uint64_t seed, int series, int run, int attempt, int series_count,
                           std::size_t objects, Design design, std::size_t arm) {
  Experiment e;
  e.series = series;
  e.run = run;
  e.attempt = attempt;
  if (design == Design::paper) {
    e.object = std::size_t(series % (series_count / 2)) % objects;
    e.arm = series >= series_count / 2 ? 1 : 0;
  } else {
    e.object = std::size_t(series) % objects;
    e.arm = arm;
  }
  e.seed = mix(mix(seed * 1000 + std::uint64_t(series)) + std::uint64_t(run) * 100 + std::uint64_t(attempt));
  std::mt19937_64 rng(e.seed);
  // Put back "approximately" at the series' start: a few centimetres and degrees off.
  std::normal_distribution<double> position(0.0, 0.03), heading(0.0, as::core::deg_to_rad(2.0));
  std::uniform_real_distribution<double> yaw(0.0, 2.0 * as::core::pi<double>);
  const auto s = series_start(seed, series);
  e.start = {s.x_m + position(rng), s.y_m + position(rng), s.yaw_rad + heading(rng)};
  e.object_yaw_rad = yaw(rng);
  return e;
}

double nearest_grip_error(double pose_rad, const std::vector<double>& grip_poses_rad) {
  double best = as::core::pi<double>;
  for (const double g : grip_poses_rad) {
    const double e = as::core::wrap_pi(pose_rad - g);
    if (std::abs(e) < std::abs(best)) best = e;
  }
  return best;
}

// The study's --without and the arm's own.
demo::Without arm_without(const demo::WorldOptions& options, const Arm& arm) {
  auto names = options.without_names;
  names.insert(names.end(), arm.without.begin(), arm.without.end());
  return demo::Without::from(names);
}

Outcome run_experiment(const Experiment& e, const Arm& arm, const as::classify::PoseClassifier& classifier,
                       const as::grip::GripPolicy<double>& policy, const as::sim::WorldParameters& base_world,
                       const std::vector<as::sim::ObjectParameters>& objects, const demo::WorldOptions& options,
                       Design design) {
  as::sim::WorldParameters world = base_world;
  world.object = objects[e.object];
  world.seed = e.seed;
  world.robot_start = e.start;
  world.object_pose = {0.0, 0.0, e.object_yaw_rad};
  auto parameters = demo::task_parameters(world, arm_without(options, arm));
  parameters.vision.zoom_planning = arm.zoom == Arm::Zoom::planner;
  parameters.vision.footprint_zoom = arm.zoom == Arm::Zoom::footprint;
  // The paper's "fixed minimal zoom level", or the arm's focal length.
  parameters.vision.fixed_focal_px = arm.focal_px > 0.0 ? arm.focal_px : world.robot.wide_focal_px;
  parameters.measure_pause_s = 2.0;
  as::sim::SimRobot robot(world);
  // The paired design selects at one zoom for every arm: the zoom planner's.
  auto selecting = parameters;
  if (design == Design::paired) selecting.vision.zoom_planning = true;
  as::task::GrippingTask task(demo::devices(robot), classifier, policy,
                              demo::operator_selection(robot, selecting, options.ideal().click), parameters);
  Outcome out;
  out.experiment = e;
  const auto& grip_poses = robot.world().parameters().object.grip_poses_rad;
  Phase previous = Phase::select_target;
  double measured_true_sum = 0.0;
  int measured_true_frames = 0;
  task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) {
    const auto t = robot.world().truth();
    if (r.phase == Phase::measure) {
      measured_true_sum += std::hypot(t.object_in_head.x(), t.object_in_head.y());
      ++measured_true_frames;
    }
    // The estimate's axis against the true one while the target is far (before classification),
    // and the tracked point against the surface point the left camera's tracked pixel sees (no
    // nominal radius in it; the pixel's ray traced in the true world, in the head frame).
    if (as::task::early_phase(r.phase) && r.target == as::task::TargetStatus::stereo) {
      const Eigen::Vector3d axis = as::task::axis_behind(r.position, parameters.object_radius_m);
      out.squared_position_error_m2 += (axis - t.object_in_head).squaredNorm();
      ++out.position_frames;
      const auto seen = robot.world().seen_at(as::geometry::Side::left, r.image_position[0]);
      if (seen.surface == as::sim::Surface::object_side || seen.surface == as::sim::Surface::object_top) {
        out.squared_surface_error_m2 += (r.position - seen.point).squaredNorm();
        ++out.surface_frames;
      }
    }
    if (previous == Phase::classify && r.phase != Phase::classify && r.phase != Phase::failed) {
      const auto& report = task.report();
      // Up to the object's symmetry: a turn it looks alike after is no error.
      const int symmetry = world.object.symmetry;
      out.pose_error_deg = as::core::rad_to_deg(
          as::core::wrap_pi(symmetry * (report.classified_pose_rad - t.gripper_pose_rad)) / symmetry);
      out.classified_class = report.object_class;
    }
    if (r.phase == Phase::grip && previous != Phase::grip) {
      out.grip_attempted = true;
      out.grip_angle_error_deg = as::core::rad_to_deg(t.grip_angle_error_rad);
      out.grip_position_mm = 1000.0 * t.grip_position_m;
    }
    previous = r.phase;
  };
  const auto& report = task.run(6000);
  out.success = report.success;
  out.failure = report.failure_message();
  out.lost = report.target_lost();
  out.lost_in = out.lost ? report.failure->phase : Phase::select_target;
  // The target too small to be taken at all (the selection found no trackable region or no
  // stereo match) is the paper's early loss at its extreme: "lost at the beginning of the
  // experiment, where the target is very small in the camera image".
  const bool not_taken = !report.success && report.last_phase == Phase::select_target;
  out.early_loss = (out.lost && as::task::early_phase(out.lost_in)) || not_taken;
  if (not_taken) out.lost_in = Phase::select_target;
  out.lost = out.lost || not_taken;
  out.frames = report.frames;
  out.knocked_over = robot.world().truth().knocked_over;
  out.measured_distance_m = report.measured_distance_m;
  if (measured_true_frames > 0) out.true_distance_m = measured_true_sum / measured_true_frames;
  if (std::isfinite(report.classified_pose_rad) && std::isfinite(report.planned_action_rad)) {
    out.planning_error_deg =
        as::core::rad_to_deg(nearest_grip_error(report.classified_pose_rad + report.planned_action_rad, grip_poses));
  }
  // A late loss still yields the orientation reached (the paper's count of 10).
  if (!out.grip_attempted && out.lost && !out.early_loss) {
    out.grip_angle_error_deg = as::core::rad_to_deg(robot.world().truth().grip_angle_error_rad);
  }
  return out;
}

// Grip planning over training sessions (issue #21): each session's policy asked for every pose
// of a 5-degree grid of each object, as the experiment asks it for a classified pose.
std::vector<study::PlanningRow> plan_grid(int session, const as::grip::GripPolicy<double>& policy,
                                   const std::vector<as::sim::ObjectParameters>& objects) {
  std::vector<study::PlanningRow> rows;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const auto& grips = objects[k].grip_poses_rad;
    for (int pose = 0; pose < 360; pose += 5) {
      study::PlanningRow r;
      r.session = session;
      r.object = k;
      r.pose_deg = pose;
      const double phi = as::core::deg_to_rad(double(pose));
      const auto decision = policy.decide({objects[k].object_class, phi});
      r.planned = decision.ok();
      if (r.planned) {
        const double action = as::core::wrap_pi(decision.action_rad);
        r.error_deg = as::core::rad_to_deg(nearest_grip_error(phi + action, grips));
        r.movement_deg = as::core::rad_to_deg(std::abs(action));
        // The grip pose the action goes to, and the one the shorter way round from the pose.
        const auto nearest_to = [&](double angle) {
          std::size_t best = 0;
          for (std::size_t g = 1; g < grips.size(); ++g) {
            if (std::abs(as::core::wrap_pi(angle - grips[g])) < std::abs(as::core::wrap_pi(angle - grips[best]))) best = g;
          }
          return best;
        };
        r.closer_side = nearest_to(phi + action) == nearest_to(phi);
      }
      rows.push_back(r);
    }
  }
  return rows;
}

const char* label_name(as::sim::LabelDesign design) {
  switch (design) {
    case as::sim::LabelDesign::banded: return "banded";
    case as::sim::LabelDesign::plain: return "plain";
    case as::sim::LabelDesign::printed: break;
  }
  return "printed";
}

// Every parameter of the simulated world the experiments ran in (the seed, start and object
// yaw are per run, the object per series), of its operator and of its judge: the JSON's `world`
// object.
void write_world(cv::FileStorage& fs, const as::sim::WorldParameters& w,
                 const std::vector<as::sim::ObjectParameters>& objects, const as::sim::OperatorParameters& o,
                 const as::sim::RatingOracleParameters& judge) {
  const auto deg = [](double rad) { return as::core::rad_to_deg(rad); };
  fs << "world" << "{";
  fs << "objects" << "[";
  for (const auto& b : objects) {
    fs << "{" << "name" << b.name << "class" << b.object_class << "label" << label_name(b.label) << "semi_axis_x_m"
       << b.semi_axis_x_m << "semi_axis_y_m" << b.semi_axis_y_m << "height_m" << b.height_m << "stand_height_m"
       << b.stand_height_m << "stand_radius_m" << b.stand_radius_m << "grip_poses_deg" << "[";
    for (const double g : b.grip_poses_rad) fs << deg(g);
    fs << "]" << "grip_acceptance_deg" << deg(b.grip_acceptance_rad) << "texture_seed" << int(b.texture_seed) << "}";
  }
  fs << "]";
  const auto& r = w.robot;
  fs << "robot" << "{" << "max_speed_m_s" << r.max_speed_m_s << "max_omega_deg_s" << deg(r.max_omega_rad_s)
     << "max_acceleration_m_s2" << r.max_acceleration_m_s2 << "max_angular_acceleration_deg_s2"
     << deg(r.max_angular_acceleration_rad_s2) << "slip_sd" << r.slip_sd << "motion_noise_sd" << r.motion_noise_sd
     << "head_in_base_m" << "[" << r.head_in_base_m.x() << r.head_in_base_m.y() << r.head_in_base_m.z() << "]"
     << "baseline_m" << r.baseline_m << "head_speed_deg_s" << deg(r.head_speed_rad_s) << "head_latency_s"
     << r.head_latency_s << "encoder_noise_deg" << deg(r.encoder_noise_rad) << "width" << r.width << "height"
     << r.height << "wide_focal_px" << r.wide_focal_px << "zoom_ratio" << r.zoom_ratio << "lens_range" << r.lens_range
     << "lens_speed_per_s" << r.lens_speed_per_s << "lens_latency_s" << r.lens_latency_s << "calibrated_sigma_px"
     << r.calibrated_sigma_px << "gripper_mouth_x_m" << r.gripper_mouth_x_m << "gripper_palm_x_m" << r.gripper_palm_x_m
     << "gripper_max_lateral_m" << r.gripper_max_lateral_m << "gripper_min_intrusion_m" << r.gripper_min_intrusion_m
     << "gripper_motion_s" << r.gripper_motion_s << "lift_motion_s" << r.lift_motion_s << "lift_height_m"
     << r.lift_height_m << "processing_s" << r.processing_s << "}";
  const auto& v = w.render;
  fs << "render" << "{" << "frame_period_s" << v.frame_period_s << "noise_sd" << v.noise_sd << "blur_sigma_px"
     << v.blur_sigma_px << "lighting_amplitude" << v.lighting_amplitude << "lighting_period_s" << v.lighting_period_s
     << "exposure_s" << v.exposure_s << "auto_exposure" << "{" << "target_grey" << v.auto_exposure.target_grey
     << "time_constant_s" << v.auto_exposure.time_constant_s << "min_gain" << v.auto_exposure.min_gain << "max_gain"
     << v.auto_exposure.max_gain << "}" << "}";
  const auto& light = w.lighting;
  fs << "lighting" << "{" << "ambient" << light.ambient << "specular" << light.specular << "shininess"
     << light.shininess << "shadows" << int(light.shadows) << "sources" << "[";
  for (const auto& source : light.sources) {
    const char* kind = source.kind == as::sim::LightSource::Kind::lamp     ? "lamp"
                       : source.kind == as::sim::LightSource::Kind::window ? "window"
                                                                           : "camera";
    fs << "{" << "kind" << kind << "where" << "[" << source.where.x() << source.where.y() << source.where.z() << "]"
       << "intensity" << source.intensity << "}";
  }
  fs << "]" << "}";
  const auto& h = w.head_error;
  fs << "head_error" << "{" << "vergence_toe_in_deg" << deg(h.vergence_toe_in_rad) << "vergence_offset_sd_deg"
     << deg(h.vergence_offset_sd_rad) << "tilt_offset_sd_deg" << deg(h.tilt_offset_sd_rad)
     << "optical_centre_offset_sd_m" << h.optical_centre_offset_sd_m << "baseline_error_sd_m" << h.baseline_error_sd_m
     << "encoder_offset_sd_deg" << deg(h.encoder_offset_sd_rad) << "}";
  const auto& l = w.lens_error;
  fs << "lens_error" << "{" << "principal_point_travel_sd_px" << l.principal_point_travel_sd_px << "focal_error_sd"
     << l.focal_error_sd << "principal_point_error_sd_px" << l.principal_point_error_sd_px << "distortion_k1_wide"
     << l.distortion_k1_wide << "distortion_k1_sd" << l.distortion_k1_sd << "}";
  const auto& body = w.body;
  fs << "body" << "{" << "visible" << int(body.visible) << "collisions" << int(body.collisions) << "base_front_x_m"
     << body.base_front_x_m << "base_back_x_m" << body.base_back_x_m << "base_half_width_m" << body.base_half_width_m
     << "gripper_height_m" << body.gripper_height_m << "jaw_height_m" << body.jaw_height_m << "jaw_thickness_m"
     << body.jaw_thickness_m << "jaw_open_half_gap_m" << body.jaw_open_half_gap_m << "jaw_closed_half_gap_m"
     << body.jaw_closed_half_gap_m << "palm_depth_m" << body.palm_depth_m << "knock_over_speed_m_s"
     << body.knock_over_speed_m_s << "albedo" << body.albedo << "}";
  fs << "operator" << "{" << "fixed_zoom_focal_px" << w.robot.wide_focal_px << "object_width_px" << o.object_width_px
     << "object_width_m" << o.object_width_m << "template_footprint_m" << o.template_footprint_m << "min_region_px"
     << o.min_region_px << "max_region_px" << o.max_region_px << "centring_steps" << o.centring_steps
     << "settle_frames" << o.settle_frames << "zoom_settle_frames" << o.zoom_settle_frames << "click_position_sd_px"
     << o.click_position_sd_px << "click_size_sd" << o.click_size_sd << "}";
  fs << "judge" << "{" << "width_deg" << deg(judge.width_rad) << "noise_sd" << judge.noise_sd << "rating_bias_sd"
     << judge.rating_bias_sd << "angle_bias_sd_deg" << deg(judge.angle_bias_sd_rad) << "wrong_rating_probability"
     << judge.wrong_rating_probability << "}";
  fs << "}";
}

void write_count(cv::FileStorage& fs, const std::string& key, int count, int of) {
  fs << key << "[" << count << of << "]";
}

// The settings that define a study: what the command line asked for, but for the threads, the
// models' folder and where the outputs go. A shard keeps them in study.yml beside its
// experiments.csv; --merge takes its shards' files only when they agree on them.
struct StudySettings {
  int series = 12, per_series = 10, trials = 30, max_attempts = 3;
  std::uint64_t seed = 1;
  Design design = Design::paper;
  // The arms by name (Arm::named; the paper's design: wide, then planner, by series), and of the
  // series the first tuning_series for choosing the best fixed focal length only.
  std::vector<std::string> arm_names{"wide", "planner"};
  int tuning_series = 0;
  int planning_sessions = 0;  // grip-training sessions for the grip planning's figures (shard 1 trains them)
  demo::WorldOptions options;
  int shard = 1, shards = 1;  // this part, 1-based, of that many

  std::vector<Arm> arm_list() const {
    std::vector<Arm> arms;
    for (const auto& name : arm_names) arms.push_back(*Arm::named(name));
    return arms;
  }
  // The work items of a case (series, run): one per arm in the paired design, one in the paper's.
  int arms() const { return design == Design::paired ? int(arm_names.size()) : 1; }
  // The work items: every (series, run), in the paired design once per arm (item i: case
  // i / arms(), arm i % arms()).
  int items() const { return series * per_series * arms(); }
  // Work item i belongs to shard c % shards + 1 of its case c = i / arms() (a case's arms in one
  // shard: the shards stay balanced and paired).
  bool holds(int item) const { return (item / arms()) % shards == shard - 1; }
  // The work item of a run.
  int item_of(const Experiment& e) const {
    return (e.series * per_series + e.run) * arms() + (design == Design::paired ? int(e.arm) : 0);
  }
  // Whether a series is for tuning only.
  bool tuning(int s) const { return s < tuning_series; }
  const char* design_name() const { return design == Design::paired ? "paired" : "paper"; }

  std::map<std::string, std::string> to_map() const {
    const auto joined = [](const std::vector<std::string>& names) {
      std::string text;
      for (const auto& name : names) text += (text.empty() ? "" : ",") + name;
      return text;
    };
    return {{"series", std::to_string(series)},
            {"per_series", std::to_string(per_series)},
            {"trials", std::to_string(trials)},
            {"max_attempts", std::to_string(max_attempts)},
            {"seed", std::to_string(seed)},
            {"design", design_name()},
            {"arms", joined(arm_names)},
            {"tuning_series", std::to_string(tuning_series)},
            {"planning_sessions", std::to_string(planning_sessions)},
            {"objects", joined(options.object_names)},
            {"processing_s", as::core::yaml_number(options.processing_s)},
            {"ideal", joined(options.ideal_names)},
            {"without", joined(options.without_names)},
            {"training_restarts", std::to_string(options.training_restarts)},
            {"shard", std::to_string(shard) + "/" + std::to_string(shards)},
            {"software_version", program::version_text()}};
  }

  // The settings of a study.yml; core::ParseError naming `file` for a missing or bad one.
  static StudySettings from_map(const std::map<std::string, std::string>& map, const std::string& file) {
    const auto text = [&](const std::string& key) {
      const auto it = map.find(key);
      if (it == map.end()) throw as::core::ParseError(file, 0, "'" + key + "' is missing");
      return it->second;
    };
    const auto integer = [&](const std::string& key, long long lo, long long hi) {
      const std::string t = text(key);
      char* end = nullptr;
      const long long v = std::strtoll(t.c_str(), &end, 10);
      if (t.empty() || *end != '\0' || v < lo || v > hi) {
        throw as::core::ParseError(file, 0, "'" + key + "' must be an integer in [" + std::to_string(lo) + ", " +
                                                std::to_string(hi) + "], got '" + t + "'");
      }
      return v;
    };
    const auto names = [&](const std::string& key, const std::vector<std::string>& known) {
      std::vector<std::string> out;
      std::stringstream list(text(key));
      for (std::string name; std::getline(list, name, ',');) {
        if (std::find(known.begin(), known.end(), name) == known.end()) {
          throw as::core::ParseError(file, 0, "'" + key + "' names an unknown part: '" + name + "'");
        }
        out.push_back(name);
      }
      return out;
    };
    StudySettings st;
    st.series = int(integer("series", 2, 100));
    st.per_series = int(integer("per_series", 1, 100));
    st.trials = int(integer("trials", 4, 400));
    st.max_attempts = int(integer("max_attempts", 1, 10));
    {
      const std::string t = text("seed");
      char* end = nullptr;
      errno = 0;
      st.seed = std::strtoull(t.c_str(), &end, 10);
      if (t.empty() || !std::isdigit(static_cast<unsigned char>(t[0])) || *end != '\0' || errno == ERANGE) {
        throw as::core::ParseError(file, 0, "'seed' must be an unsigned 64-bit integer, got '" + t + "'");
      }
    }
    const std::string design = text("design");
    if (design != "paper" && design != "paired") {
      throw as::core::ParseError(file, 0, "'design' must be paper or paired, got '" + design + "'");
    }
    st.design = design == "paired" ? Design::paired : Design::paper;
    st.options.object_names = names("objects", as::sim::object_names());
    if (st.options.object_names.empty()) throw as::core::ParseError(file, 0, "'objects' names none");
    for (std::size_t i = 0; i < st.options.object_names.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (st.options.object_names[i] == st.options.object_names[j]) {
          throw as::core::ParseError(file, 0, "'objects' names " + st.options.object_names[i] + " twice");
        }
      }
    }
    st.options.ideal_names = names("ideal", demo::IdealParts::names());
    st.options.without_names = names("without", demo::Without::names());
    const std::string processing = text("processing_s");
    char* end = nullptr;
    st.options.processing_s = std::strtod(processing.c_str(), &end);
    if (processing.empty() || *end != '\0' || !(st.options.processing_s >= 0.0 && st.options.processing_s <= 5.0)) {
      throw as::core::ParseError(file, 0, "'processing_s' must be a number in [0, 5], got '" + processing + "'");
    }
    // Shards written before the restarts (2026-12-24) ran without them.
    st.options.training_restarts = map.count("training_restarts") ? int(integer("training_restarts", 0, 1000)) : 0;
    const std::string shard = text("shard");
    char rest = 0;
    if (std::sscanf(shard.c_str(), "%d/%d%c", &st.shard, &st.shards, &rest) != 2 || st.shards < 1 || st.shard < 1 ||
        st.shard > st.shards) {
      throw as::core::ParseError(file, 0, "'shard' must be I/N with 1 <= I <= N, got '" + shard + "'");
    }
    st.arm_names.clear();
    std::stringstream arms(text("arms"));
    for (std::string name; std::getline(arms, name, ',');) st.arm_names.push_back(name);
    st.tuning_series = int(integer("tuning_series", 0, 99));
    st.planning_sessions = int(integer("planning_sessions", 0, 100));
    if (const auto problem = st.problem()) throw as::core::ParseError(file, 0, *problem);
    return st;
  }

  // What makes the settings no study, if anything: arms unknown, repeated, without the planner
  // or (the paper's design) other than wide and planner; tuning series in the paper's design or
  // leaving no series to test; an object with fewer series than another in an arm, or among the
  // tuning or test series.
  std::optional<std::string> problem() const {
    for (std::size_t i = 0; i < arm_names.size(); ++i) {
      if (!Arm::named(arm_names[i])) return "arm '" + arm_names[i] + "' is unknown (" + Arm::help + ")";
      if (std::find(arm_names.begin(), arm_names.begin() + long(i), arm_names[i]) != arm_names.begin() + long(i)) {
        return "arm '" + arm_names[i] + "' is named twice";
      }
    }
    if (design == Design::paper && arm_names != std::vector<std::string>{"wide", "planner"}) {
      return std::string("the paper's design has the arms wide and planner only (--arms and --ablations need "
                         "--design paired)");
    }
    if (std::find(arm_names.begin(), arm_names.end(), "planner") == arm_names.end() || arm_names.size() < 2) {
      return std::string("the arms must include planner and another");
    }
    if (tuning_series > 0 && design == Design::paper) return std::string("--tuning-series needs --design paired");
    if (tuning_series >= series) return "--tuning-series " + std::to_string(tuning_series) + " leaves no series to test";
    const int objects = int(options.object_names.size());
    const int per_arm = design == Design::paper ? series / 2 : series - tuning_series;
    if ((design == Design::paper && series % 2 != 0) || per_arm % objects != 0 || tuning_series % objects != 0) {
      return "--series " + std::to_string(series) + (tuning_series > 0 ? " (" + std::to_string(tuning_series) + " for tuning)" : "") +
             " does not give every object the same number of series in each arm (" + std::to_string(objects) +
             " objects, the " + design_name() + " design)";
    }
    return std::nullopt;
  }
};

// "I/N" with 1 <= I <= N (CLI11's validator for --shard).
struct ShardValidator : CLI::Validator {
  ShardValidator() {
    name_ = "I/N";
    func_ = [](const std::string& text) {
      int i = 0, n = 0;
      char rest = 0;
      if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &rest) != 2 || n < 1 || i < 1 || i > n) {
        return std::string("must be I/N with 1 <= I <= N");
      }
      return std::string();
    };
  }
};

std::string clock_text(double seconds) {
  char text[32];
  const long s = std::lround(std::max(0.0, seconds));
  std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

int report(const std::vector<Outcome>& all, const std::vector<study::PlanningRow>& planning_rows,
           const StudySettings& st, int threads, double training_s, double wall_s, const std::string& json,
           const std::string& out);

// --merge: the shards' experiments.csv and study.yml; the report of all their runs.
int merge(const std::vector<std::string>& folders, const std::string& json, const std::string& out) {
  for (const auto& folder : folders) {
    if (!out.empty() && fs::exists(out) && fs::exists(folder) && fs::equivalent(out, folder)) {
      throw as::core::InvalidArgument("--out " + out + " is a shard's folder: the merge would overwrite its runs");
    }
  }
  std::vector<Outcome> all;
  std::vector<study::PlanningRow> planning;  // shard 1's
  std::optional<StudySettings> first;
  std::vector<int> seen;
  double training_s = 0.0, wall_s = 0.0;
  int threads = 0;
  for (const auto& folder : folders) {
    const std::string settings_file = folder + "/study.yml";
    const auto map = as::core::read_yaml_file(settings_file, [&](const YAML::Node& root) {
      return as::core::FileKey{settings_file, ""}.string_map(root, "study");
    });
    const StudySettings st = StudySettings::from_map(map, settings_file);
    if (!first) {
      first = st;
      seen.assign(std::size_t(st.shards), 0);
    }
    auto a = st.to_map(), b = first->to_map();
    a.erase("shard"), b.erase("shard");
    if (st.shards != first->shards) a["shards"] = std::to_string(st.shards), b["shards"] = std::to_string(first->shards);
    // The first setting the shards differ in, named.
    for (const auto* settings : {&a, &b}) {
      for (const auto& [name, unused] : *settings) {
        const auto value = [&](const std::map<std::string, std::string>& m) {
          const auto it = m.find(name);
          return it == m.end() ? std::string("missing") : "'" + it->second + "'";
        };
        if (value(a) != value(b)) {
          throw as::core::ParseError(settings_file, 0, "is another study's than " + folders.front() + "'s: its " +
                                                           name + " is " + value(a) + ", not " + value(b));
        }
      }
    }
    if (seen[std::size_t(st.shard - 1)]++ > 0) {
      throw as::core::ParseError(settings_file, 0, "shard " + std::to_string(st.shard) + " is given twice");
    }
    const std::string csv = folder + "/experiments.csv";
    const auto outcomes = study::read_outcomes(csv, st.options.object_names, st.arm_names);
    // Every row one of this shard's runs, each (item, attempt) once, every item of the shard there.
    std::set<std::pair<int, int>> runs;
    for (const auto& o : outcomes) {
      const auto& e = o.experiment;
      const int item = st.item_of(e);
      if (e.series >= st.series || e.run >= st.per_series || e.attempt >= st.max_attempts || !st.holds(item) ||
          (st.design == Design::paper && e.arm != (e.series >= st.series / 2 ? 1u : 0u))) {
        throw as::core::ParseError(csv, 0, "holds a run that is not shard " + std::to_string(st.shard) + "'s (series " +
                                               std::to_string(e.series + 1) + ", run " + std::to_string(e.run + 1) + ")");
      }
      if (!runs.insert({item, e.attempt}).second) {
        throw as::core::ParseError(csv, 0, "holds series " + std::to_string(e.series + 1) + ", run " +
                                               std::to_string(e.run + 1) + ", attempt " + std::to_string(e.attempt) +
                                               " twice");
      }
    }
    for (int item = 0; item < st.items(); ++item) {
      if (st.holds(item) && runs.count({item, 0}) == 0) {
        throw as::core::ParseError(csv, 0, "lacks work item " + std::to_string(item) + " of its shard");
      }
    }
    // An item's attempts run 0, 1, ... without a gap, each but the last lost early.
    for (const auto& o : outcomes) {
      const auto& e = o.experiment;
      const bool next = runs.count({st.item_of(e), e.attempt + 1}) > 0;
      if ((e.attempt > 0 && runs.count({st.item_of(e), e.attempt - 1}) == 0) || (next && !o.early_loss)) {
        throw as::core::ParseError(csv, 0, "holds series " + std::to_string(e.series + 1) + ", run " +
                                               std::to_string(e.run + 1) + "'s attempts out of order");
      }
    }
    all.insert(all.end(), outcomes.begin(), outcomes.end());
    if (st.shard == 1 && st.planning_sessions > 0) {
      planning = study::read_planning(folder + "/planning.csv", st.options.object_names);
      // Every session's every object at every pose of the grid, once.
      std::set<std::tuple<int, std::size_t, double>> poses;
      bool on_grid = true;
      for (const auto& r : planning) {
        poses.insert({r.session, r.object, r.pose_deg});
        on_grid = on_grid && r.session < st.planning_sessions && r.pose_deg >= 0.0 && r.pose_deg < 360.0 &&
                  std::fmod(r.pose_deg, 5.0) == 0.0;
      }
      const std::size_t expected = std::size_t(st.planning_sessions) * st.options.object_names.size() * 72;
      if (!on_grid || poses.size() != planning.size() || planning.size() != expected) {
        throw as::core::ParseError(folder + "/planning.csv", 0,
                                   "holds " + std::to_string(planning.size()) + " poses, not the study's " +
                                       std::to_string(expected) + " (sessions x objects x 72, each once)");
      }
    }
    const auto times = as::core::read_yaml_file(folder + "/times.yml", [&](const YAML::Node& root) {
      const as::core::FileKey key{folder + "/times.yml", ""};
      return std::tuple{key.finite(root, "training_s"), key.finite(root, "wall_s"), key.integer(root, "threads", 1, 64)};
    });
    training_s = std::max(training_s, std::get<0>(times));
    wall_s = std::max(wall_s, std::get<1>(times));
    threads = std::max(threads, std::get<2>(times));
  }
  for (int k = 0; k < first->shards; ++k) {
    if (seen[std::size_t(k)] == 0) {
      throw as::core::ParseError(folders.front() + "/study.yml", 0,
                                 "shard " + std::to_string(k + 1) + " of " + std::to_string(first->shards) +
                                     " is missing from the folders given");
    }
  }
  std::sort(all.begin(), all.end(), [](const Outcome& x, const Outcome& y) {
    const auto& a = x.experiment;
    const auto& b = y.experiment;
    return std::tie(a.series, a.run, a.arm, a.attempt) < std::tie(b.series, b.run, b.arm, b.attempt);
  });
  StudySettings whole = *first;
  whole.shard = whole.shards = 1;
  std::printf("merged %zu runs from %zu shards\n", all.size(), folders.size());
  return report(all, planning, whole, threads, training_s, wall_s, json, out);
}

int run(int argc, char** argv) {
  CLI::App app{"The paper's gripping experiments (section 3) repeated in the simulated world"};
  StudySettings st;
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  std::string models, json, out, shard;
  std::vector<std::string> merge_folders;
  app.add_option("--series", st.series, "series of experiments (the first half with fixed zoom)")
      ->check(CLI::Range(2, 100));
  app.add_option("--per-series", st.per_series, "experiments per series that get past classification")
      ->check(CLI::Range(1, 100));
  app.add_option("--seed", st.seed, "random seed of everything");
  app.add_option("--design", st.design,
                 "paper: the first half of the series with the fixed zoom, the second with zoom planning; paired: "
                 "every run by every arm (--arms) from the same start, object, yaw, noise and selection zoom")
      ->transform(CLI::CheckedTransformer(std::map<std::string, Design>{{"paper", Design::paper},
                                                                        {"paired", Design::paired}}));
  app.add_option("--threads", threads, "experiments run in parallel")->check(CLI::Range(1, 64));
  app.add_option("--trials", st.trials, "grip-training trials per object (section 3.1)")->check(CLI::Range(4, 400));
  app.add_option("--max-attempts", st.max_attempts, "an experiment lost early is repeated up to this many times in all")
      ->check(CLI::Range(1, 10));
  app.add_option("--models", models, "folder to load the trained models from, or to save them to");
  app.add_option("--json", json, "write the figures as JSON");
  CLI::Option* out_option =
      app.add_option("--out", out, "folder for experiments.csv and planning.csv (a shard's: also study.yml, times.yml); plot_figures.py draws them");
  CLI::Option* shard_option =
      app.add_option("--shard", shard, "run part I of N of the runs (every N-th (series, run) from the I-th); needs --out")
          ->check(ShardValidator())
          ->needs(out_option);
  CLI::Option* merge_option =
      app.add_option("--merge", merge_folders, "make the figures of the shards' --out folders instead of running")
          ->excludes(shard_option);
  app.add_option("--arms", st.arm_names, Arm::help)->delimiter(',')->excludes(merge_option);
  bool ablations = false;
  app.add_flag("--ablations", ablations,
               "add an arm per addition of ours switched off (without-X, the planner otherwise), and without-all")
      ->excludes(merge_option);
  app.add_option("--planning-sessions", st.planning_sessions,
                 "train this many more grip sessions (seeds of their own) for the grip planning's figures over sessions")
      ->check(CLI::Range(0, 100))
      ->excludes(merge_option);
  app.add_option("--tuning-series", st.tuning_series,
                 "the first this many series choose the best fixed focal length and are left out of the figures")
      ->check(CLI::Range(0, 99))
      ->excludes(merge_option);
  st.options.add_to(app, true);  // its callback checks --ideal time against --processing-s
  if (const auto status = program::parse(app, argc, argv)) return *status;
  if (merge_option->count() > 0) return merge(merge_folders, json, out);
  if (ablations) {
    for (const auto& part : demo::Without::names()) {
      const std::string name = "without-" + part;
      if (std::find(st.arm_names.begin(), st.arm_names.end(), name) == st.arm_names.end()) st.arm_names.push_back(name);
    }
  }
  // The objects in turn: every arm sees each equally often.
  if (const auto problem = st.problem()) {
    std::fprintf(stderr, "grip_experiment: %s\n", problem->c_str());
    return program::usage_error;
  }
  if (!shard.empty()) std::sscanf(shard.c_str(), "%d/%d", &st.shard, &st.shards);
  const auto& options = st.options;
  const auto ideal = options.ideal();
  const auto without = options.without();
  const auto objects = options.objects();
  const auto arms = st.arm_list();
  const auto wall_start = std::chrono::steady_clock::now();

  // Training (section 3.1), once for all experiments.
  as::sim::WorldParameters world;
  options.apply(world);
  for (const auto& arm : arms) {
    const double widest = world.robot.wide_focal_px, longest = widest * world.robot.zoom_ratio;
    if (arm.fixed() && arm.focal_px > 0.0 && !(arm.focal_px >= widest && arm.focal_px <= longest)) {
      std::fprintf(stderr, "grip_experiment: arm %s is beyond the lenses' %.0f-%.0f px\n", arm.name.c_str(), widest,
                   longest);
      return program::usage_error;
    }
  }
  const as::sim::WorldParameters experiment_world = world;
  world.seed = st.seed;
  const auto parameters = demo::task_parameters(world, without);
  const demo::TrainedModels trained = demo::load_or_train(
      models, demo::training_settings(world, st.trials, st.seed + 100, options),
      [&](as::classify::WaveletPoseClassifier& c) { demo::train_classifier(c, world, parameters, without); },
      [&](const as::classify::WaveletPoseClassifier& c) {
        return demo::train_grip_objects(world, objects, c, st.trials, st.seed + 100, threads, ideal.judge_parameters(),
                                        ideal.click, without, st.options.training_restarts);
      });
  const auto& learner = trained.learner;
  const auto policy = learner.policy();
  // Each arm's classifier: the trained one, or, for an arm that switches off one of the
  // classifier's additions (align, shading), one trained without it (deterministic: every shard
  // trains the same); the grip policy is the trained one in every arm.
  std::vector<const as::classify::WaveletPoseClassifier*> arm_classifier;
  std::vector<std::unique_ptr<as::classify::WaveletPoseClassifier>> variants;
  {
    const auto same = [](const as::classify::WaveletClassifierParameters& a,
                         const as::classify::WaveletClassifierParameters& b) {
      return a.normalise_shading == b.normalise_shading && a.alignment.searches() == b.alignment.searches();
    };
    std::vector<as::classify::WaveletClassifierParameters> variant_parameters;
    for (const auto& arm : arms) {
      const auto arm_off = arm_without(options, arm);
      const auto wanted = arm_off.classifier();
      if (same(wanted, without.classifier())) {
        arm_classifier.push_back(&trained.classifier);
        continue;
      }
      std::size_t k = 0;
      while (k < variants.size() && !same(variant_parameters[k], wanted)) ++k;
      if (k == variants.size()) {
        variants.push_back(std::make_unique<as::classify::WaveletPoseClassifier>());
        variant_parameters.push_back(wanted);
        demo::train_classifier(*variants.back(), world, demo::task_parameters(world, arm_off), arm_off);
        std::printf("classifier trained for arm %s (its own additions off)\n", arm.name.c_str());
      }
      arm_classifier.push_back(variants[k].get());
    }
  }
  const double training_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf("training: %zu grip trials, %.1f s\n", learner.episodes().size(), training_s);

  // Grip planning over sessions (shard 1): planning_sessions more training sessions, each with
  // its own seeds, every session's policy asked for a 5-degree grid of each object's poses.
  std::vector<study::PlanningRow> planning;
  if (st.planning_sessions > 0 && st.shard == 1) {
    std::vector<std::vector<study::PlanningRow>> per_session(std::size_t(st.planning_sessions));
    const auto planning_start = std::chrono::steady_clock::now();
    demo::parallel_for(per_session.size(), threads, [&](std::size_t k) {
      const std::uint64_t session_seed = mix(st.seed * 1000 + 500 + k);
      const auto session = demo::train_grip_objects(world, objects, trained.classifier, st.trials, session_seed, 1,
                                                    ideal.judge_parameters(), ideal.click, without,
                                                    st.options.training_restarts);
      per_session[k] = plan_grid(int(k), session.policy(), objects);
    });
    for (const auto& rows : per_session) planning.insert(planning.end(), rows.begin(), rows.end());
    std::printf("grip planning: %d sessions of %d trials per object, %.1f s\n", st.planning_sessions, st.trials,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - planning_start).count());
  }

  // The experiments: one work item per (series, run) of this shard, in the paired design per arm
  // of it; an early loss is repeated within the item.
  std::vector<int> items;
  for (int i = 0; i < st.items(); ++i) {
    if (st.holds(i)) items.push_back(i);
  }
  std::vector<std::vector<Outcome>> slots(items.size());
  std::size_t done = 0;
  std::mutex print;
  const auto runs_start = std::chrono::steady_clock::now();
  demo::parallel_for(items.size(), threads, [&](std::size_t k) {
    const int i = items[k], c = i / st.arms(), s = c / st.per_series, r = c % st.per_series;
    for (int attempt = 0; attempt < st.max_attempts; ++attempt) {
      const auto e = make_experiment(st.seed, s, r, attempt, st.series, objects.size(), st.design,
                                     std::size_t(i % st.arms()));
      auto o = run_experiment(e, arms[e.arm], *arm_classifier[e.arm], policy, experiment_world, objects, options,
                              st.design);
      const bool repeat = o.early_loss && attempt + 1 < st.max_attempts;
      {
        std::lock_guard<std::mutex> lock(print);
        if (!repeat) ++done;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - runs_start).count();
        const double left = done > 0 ? elapsed / double(done) * double(items.size() - done) : 0.0;
        std::printf("[%zu/%zu %s, %s left] series %2d run %2d%s %-6s %-13s %s  pose err %6.1f  grip err %6.1f deg  "
                    "grip pos %5.1f mm  (%d frames)\n",
                    done, items.size(), clock_text(elapsed).c_str(), clock_text(left).c_str(), s + 1, r + 1,
                    attempt > 0 ? "'" : " ", objects[o.experiment.object].name.c_str(),
                    arms[o.experiment.arm].name.c_str(),
                    o.success ? "gripped " : (o.early_loss ? "lost early" : "failed  "), o.pose_error_deg,
                    o.grip_angle_error_deg, o.grip_position_mm, o.frames);
        if (!o.success) {
          std::printf("    %s%s\n", o.failure.c_str(), o.knocked_over ? " (knocked the object over)" : "");
        }
        std::fflush(stdout);
      }
      slots[k].push_back(std::move(o));
      if (!repeat) break;
    }
  });
  std::vector<Outcome> all;
  for (auto& slot : slots) all.insert(all.end(), slot.begin(), slot.end());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (st.shards > 1 || !out.empty()) {
    fs::create_directories(out);
    YAML::Emitter settings;
    as::core::emit_string_map(settings, st.to_map());
    as::core::write_yaml_file(out + "/study.yml", settings);
    YAML::Emitter times;
    times << YAML::BeginMap << YAML::Key << "training_s" << YAML::Value << as::core::yaml_number(training_s)
          << YAML::Key << "wall_s" << YAML::Value << as::core::yaml_number(wall_s) << YAML::Key << "threads"
          << YAML::Value << threads << YAML::EndMap;
    as::core::write_yaml_file(out + "/times.yml", times);
  }
  return report(all, planning, st, threads, training_s, wall_s, json, out);
}

// cv::FileStorage writes a non-finite number as .Nan / .Inf, which is not JSON: the file's
// not-measured figures become null.
void json_nulls(const std::string& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  // Only where a value stands: after a key's colon, an array's bracket or a comma.
  static const std::regex non_finite(R"(([:\[,]\s*)(-?\.Inf|\.Nan)\b)");
  std::ofstream(file) << std::regex_replace(text.str(), non_finite, "$1null");
}

// The figures of `all` (every run of the study `st`, or of its shard), printed beside the
// paper's, as JSON (`json`) and as experiments.csv (and planning.csv) in `out`.
int report(const std::vector<Outcome>& all, const std::vector<study::PlanningRow>& planning_rows,
           const StudySettings& st, int threads, double training_s, double wall_s, const std::string& json,
           const std::string& out) {
  const auto& options = st.options;
  const auto ideal = options.ideal();
  const auto without = options.without();
  const auto objects = options.objects();
  const auto arm_specs = st.arm_list();
  std::vector<std::string> object_names;
  for (const auto& o : objects) object_names.push_back(o.name);
  as::sim::WorldParameters world;
  options.apply(world);
  world.seed = st.seed;
  const auto parameters = demo::task_parameters(world, without);
  const int series = st.series, per_series = st.per_series;
  const std::uint64_t seed = st.seed;
  const auto arm_index = [&](const char* name) {
    const auto it = std::find(st.arm_names.begin(), st.arm_names.end(), name);
    return it == st.arm_names.end() ? -1 : int(it - st.arm_names.begin());
  };
  const int wide = arm_index("wide"), planner = arm_index("planner");

  // The paper's table: the test series' runs of the paper's two arms, the fixed minimal zoom
  // (wide) and zoom planning (planner); every run of the paper's design.
  std::vector<Outcome> headline;
  for (const auto& o : all) {
    if (!st.tuning(o.experiment.series) && (int(o.experiment.arm) == wide || int(o.experiment.arm) == planner)) {
      headline.push_back(o);
    }
  }
  int late = 0, attempts = 0, within = 0, gripped = 0, knocked = 0, classified = 0, class_correct = 0;
  std::vector<double> pose, planning, grip_angle, grip_position, distance_error;
  double se_fixed = 0.0, se_planned = 0.0;
  int n_fixed = 0, n_planned = 0;
  for (const auto& o : headline) {
    if (o.lost && !o.early_loss) ++late;
    if (o.success) ++gripped;
    if (o.knocked_over) ++knocked;
    if (o.classified_class >= 0) {
      ++classified;
      if (o.classified_class == objects[o.experiment.object].object_class) ++class_correct;
    }
    if (int(o.experiment.arm) == planner) {
      se_planned += o.squared_position_error_m2, n_planned += o.position_frames;
    } else {
      se_fixed += o.squared_position_error_m2, n_fixed += o.position_frames;
    }
    if (std::isfinite(o.grip_angle_error_deg)) {
      ++attempts;
      if (std::abs(o.grip_angle_error_deg) <= as::core::rad_to_deg(objects[o.experiment.object].grip_acceptance_rad)) ++within;
    }
    pose.push_back(o.pose_error_deg);
    planning.push_back(o.planning_error_deg);
    grip_angle.push_back(o.grip_angle_error_deg);
    grip_position.push_back(o.grip_position_mm);
    distance_error.push_back(1000.0 * (o.measured_distance_m - o.true_distance_m));
  }
  const int experiments = int(headline.size());
  const auto planning_stats = study::mean_sd(planning), position_stats = study::mean_sd(grip_position),
             distance_stats = study::mean_sd(distance_error);
  const double rms_fixed = n_fixed > 0 ? std::sqrt(se_fixed / n_fixed) : not_measured;
  const double rms_planned = n_planned > 0 ? std::sqrt(se_planned / n_planned) : not_measured;
  const auto p = [](const std::vector<double>& v, double q) { return study::percentile(study::absolute(v), q); };

  // Every arm on the test series (in the paper's design each arm its own series' starts, in the
  // paired design the same): early and late losses (the share of the arm's runs, repeated
  // attempts included, as the paper counts them) and the 3-D error at the true surface point
  // before classification (Outcome::surface_error_m) over the runs not lost, with 95 % intervals
  // of a bootstrap that resamples whole series (a series' runs share its start).
  using Runs = std::vector<const Outcome*>;
  std::map<int, Runs> by_series, tuning_by_series;
  for (const auto& o : all) (st.tuning(o.experiment.series) ? tuning_by_series : by_series)[o.experiment.series].push_back(&o);
  const auto in_arms = [](const Runs& runs, std::initializer_list<int> arms) {
    Runs kept;
    for (const Outcome* o : runs) {
      if (std::find(arms.begin(), arms.end(), int(o->experiment.arm)) != arms.end()) kept.push_back(o);
    }
    return kept;
  };
  // The test series' runs of the given arms, as clusters (one per series).
  const auto clusters_of = [&](std::initializer_list<int> arms) {
    std::vector<study::Cluster<const Outcome*>> clusters;
    for (const auto& entry : by_series) {
      Runs runs = in_arms(entry.second, arms);
      if (!runs.empty()) clusters.push_back(std::move(runs));
    }
    return clusters;
  };
  const auto early_rate = [](const Runs& runs) {
    int early = 0;
    for (const Outcome* o : runs) early += o->early_loss;
    return runs.empty() ? not_measured : double(early) / double(runs.size());
  };
  const auto late_rate = [](const Runs& runs) {
    int late_losses = 0;
    for (const Outcome* o : runs) late_losses += o->lost && !o->early_loss;
    return runs.empty() ? not_measured : double(late_losses) / double(runs.size());
  };
  const auto errors_of = [](const Runs& runs) {
    std::vector<double> errors;
    for (const Outcome* o : runs) {
      if (!o->lost && std::isfinite(o->surface_error_m())) errors.push_back(o->surface_error_m());
    }
    return errors;
  };
  const auto median_error = [&](const Runs& runs) { return study::percentile(errors_of(runs), 0.5); };
  // Per case, two arms' first attempts (the paired design's pairs).
  using Pair = std::array<const Outcome*, 2>;
  const auto pairs_of = [](const Runs& runs, int a, int b) {
    std::map<std::pair<int, int>, Pair> pairs;
    for (const Outcome* o : runs) {
      if (o->experiment.attempt != 0) continue;
      const int arm = int(o->experiment.arm);
      if (arm == a || arm == b) pairs[{o->experiment.series, o->experiment.run}][arm == a ? 0 : 1] = o;
    }
    std::vector<Pair> complete;
    for (const auto& entry : pairs) {
      if (entry.second[0] && entry.second[1]) complete.push_back(entry.second);
    }
    return complete;
  };
  // The pairs the error comparison uses: neither run lost, both with an error.
  const auto error_pairs = [](const std::vector<Pair>& pairs) {
    std::vector<Pair> kept;
    for (const auto& pair : pairs) {
      if (!pair[0]->lost && !pair[1]->lost && std::isfinite(pair[0]->surface_error_m()) &&
          std::isfinite(pair[1]->surface_error_m())) {
        kept.push_back(pair);
      }
    }
    return kept;
  };
  // Two comparisons of arm b with arm a. `error`: how much lower b's 3-D error is than a's,
  // 1 - median(b) / median(a) (paired: over the pairs neither lost; paper: each arm's runs not
  // lost); otherwise how many fewer early losses b has than a, as a share of the runs (paired: of
  // the pairs).
  enum class Compared { error, early_losses };
  const auto of_pairs = [&](const std::vector<Pair>& pairs, Compared what) {
    if (what == Compared::error) {
      std::vector<double> ea, eb;
      for (const auto& pair : error_pairs(pairs)) {
        ea.push_back(pair[0]->surface_error_m()), eb.push_back(pair[1]->surface_error_m());
      }
      return 1.0 - study::percentile(eb, 0.5) / study::percentile(ea, 0.5);
    }
    double drop = 0.0;
    for (const auto& pair : pairs) drop += double(pair[0]->early_loss) - double(pair[1]->early_loss);
    return pairs.empty() ? not_measured : drop / double(pairs.size());
  };
  const auto of_runs = [&](const Runs& runs, int a, int b, Compared what) {
    if (what == Compared::error) return 1.0 - median_error(in_arms(runs, {b})) / median_error(in_arms(runs, {a}));
    return early_rate(in_arms(runs, {a})) - early_rate(in_arms(runs, {b}));
  };
  // A comparison of arms a and b: its value and 95 % interval, resampling whole series (paired:
  // the series' pairs, a series drawn twice counted twice; paper: each arm's series apart), and
  // whether the runs the comparison uses are enough for a verdict (10 pairs, or 10 runs per arm).
  struct Comparison {
    double value = not_measured;
    study::Interval ci;
    bool enough = false;
  };
  const auto compare = [&](int a, int b, Compared what) {
    Comparison c;
    if (a < 0 || b < 0 || a == b) return c;
    if (st.design == Design::paired) {
      std::vector<study::Cluster<Pair>> clusters;
      std::vector<Pair> every_pair;
      for (const auto& entry : by_series) {
        auto pairs = pairs_of(entry.second, a, b);
        every_pair.insert(every_pair.end(), pairs.begin(), pairs.end());
        if (!pairs.empty()) clusters.push_back(std::move(pairs));
      }
      const auto of = [&](const std::vector<Pair>& pairs) { return of_pairs(pairs, what); };
      c.value = of(every_pair);
      c.ci = study::bootstrap_95(std::vector<std::vector<study::Cluster<Pair>>>{clusters}, of, seed);
      c.enough = (what == Compared::error ? error_pairs(every_pair).size() : every_pair.size()) >= 10;
      return c;
    }
    const std::vector<std::vector<study::Cluster<const Outcome*>>> strata{clusters_of({a}), clusters_of({b})};
    Runs both;
    for (const auto& stratum : strata) {
      for (const auto& runs : stratum) both.insert(both.end(), runs.begin(), runs.end());
    }
    const auto of = [&](const Runs& runs) { return of_runs(runs, a, b, what); };
    c.value = of(both);
    c.ci = study::bootstrap_95(strata, of, seed);
    const auto used = [&](int arm) {
      const Runs runs = in_arms(both, {arm});
      return what == Compared::error ? errors_of(runs).size() : runs.size();
    };
    c.enough = used(a) >= 10 && used(b) >= 10;
    return c;
  };
  struct ArmFigures {
    std::string name;
    int runs = 0, early = 0, late = 0, gripped = 0, attempts = 0, within = 0;
    std::vector<double> errors, pose, grip_angle;
    study::Interval early_ci, late_ci, median_ci;
    double median = not_measured, q25 = not_measured, q75 = not_measured;
    Comparison error_reduction, early_drop;  // by the planner, against this arm
  };
  std::vector<ArmFigures> arms(arm_specs.size());
  for (std::size_t k = 0; k < arms.size(); ++k) {
    auto& arm = arms[k];
    arm.name = arm_specs[k].name;
    Runs runs;
    for (const auto& entry : by_series) {
      const Runs in_arm = in_arms(entry.second, {int(k)});
      runs.insert(runs.end(), in_arm.begin(), in_arm.end());
    }
    arm.runs = int(runs.size());
    for (const Outcome* o : runs) {
      arm.early += o->early_loss, arm.late += o->lost && !o->early_loss, arm.gripped += o->success;
      if (std::isfinite(o->grip_angle_error_deg)) {
        ++arm.attempts;
        arm.within += std::abs(o->grip_angle_error_deg) <=
                      as::core::rad_to_deg(objects[o->experiment.object].grip_acceptance_rad);
      }
      arm.pose.push_back(o->pose_error_deg);
      arm.grip_angle.push_back(o->grip_angle_error_deg);
    }
    arm.errors = errors_of(runs);
    arm.median = study::percentile(arm.errors, 0.5);
    arm.q25 = study::percentile(arm.errors, 0.25);
    arm.q75 = study::percentile(arm.errors, 0.75);
    const std::vector<std::vector<study::Cluster<const Outcome*>>> strata{clusters_of({int(k)})};
    arm.early_ci = study::bootstrap_95(strata, early_rate, seed);
    arm.late_ci = study::bootstrap_95(strata, late_rate, seed);
    arm.median_ci = study::bootstrap_95(strata, median_error, seed);
    arm.error_reduction = compare(int(k), planner, Compared::error);
    arm.early_drop = compare(int(k), planner, Compared::early_losses);
  }
  // The best fixed focal length: on the tuning series, the fixed arm whose median 3-D error is
  // lowest, a lost run counting as the worst error (so an arm that loses the target does not win
  // on the few runs it keeps); without tuning series the wide arm (the paper's).
  struct Tuned {
    std::string arm;
    double criterion = not_measured;
  };
  std::vector<Tuned> tuned;
  int best_fixed = -1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < arm_specs.size(); ++k) {
    if (!arm_specs[k].fixed() || st.tuning_series == 0) continue;
    std::vector<double> errors;
    for (const auto& entry : tuning_by_series) {
      for (const Outcome* o : in_arms(entry.second, {int(k)})) {
        const double e = o->surface_error_m();
        errors.push_back(o->lost || !std::isfinite(e) ? std::numeric_limits<double>::max() : e);
      }
    }
    tuned.push_back({arm_specs[k].name, study::percentile(errors, 0.5)});
    if (tuned.back().criterion < best) best = tuned.back().criterion, best_fixed = int(k);
  }
  if (best_fixed < 0) best_fixed = wide;
  for (std::size_t k = 0; k < arm_specs.size() && best_fixed < 0; ++k) {
    if (arm_specs[k].fixed()) best_fixed = int(k);
  }
  // A median within the lost runs (at or beyond half the sentinel) is "lost".
  const auto lost_criterion = [](double c) { return c >= 0.5 * std::numeric_limits<double>::max(); };
  const auto criterion_text = [&](double c) {
    char text[32];
    if (lost_criterion(c)) return std::string("lost");
    std::snprintf(text, sizeof text, "%.1f mm", 1000.0 * c);
    return std::string(text);
  };
  // The paper's claims: the zoom planning's lower 3-D error (the group's zoom paper: up to 42 %
  // lower than a fixed focal length; against the best fixed focal length) and its fewer early
  // losses (11 of 71 against 2 of 62; against the fixed minimal zoom, as the paper ran it).
  struct Claim {
    const char* name;
    Comparison comparison;
  };
  const std::vector<Claim> claims{{"zoom_3d_error_reduction", compare(best_fixed, planner, Compared::error)},
                                  {"early_loss_reduction", compare(wide, planner, Compared::early_losses)}};
  const auto arm_of = [&](int k) -> const ArmFigures& {
    static const ArmFigures none = [] {
      ArmFigures f;
      f.name = "-";
      return f;
    }();
    return k >= 0 ? arms[std::size_t(k)] : none;
  };

  // Grip planning over the sessions: the planning error (the pose after the action less the
  // nearest grip pose) over every session's planned poses, its mean's 95 % interval resampling
  // whole sessions, the share of poses planned to the grip pose the shorter way round, and how
  // far round the object the plans go.
  struct PlanningFigures {
    int sessions = 0, poses = 0, planned = 0, closer = 0;
    study::MeanSd error, movement;
    study::Interval mean_ci;
    std::vector<study::MeanSd> per_session;
  } grip_planning;
  {
    std::map<int, std::vector<const study::PlanningRow*>> sessions;
    for (const auto& r : planning_rows) sessions[r.session].push_back(&r);
    std::vector<double> errors, movements;
    for (const auto& r : planning_rows) {
      ++grip_planning.poses;
      if (!r.planned) continue;
      ++grip_planning.planned;
      grip_planning.closer += r.closer_side;
      errors.push_back(r.error_deg);
      movements.push_back(r.movement_deg);
    }
    grip_planning.sessions = int(sessions.size());
    grip_planning.error = study::mean_sd(errors);
    grip_planning.movement = study::mean_sd(movements);
    std::vector<study::Cluster<const study::PlanningRow*>> clusters;
    for (const auto& [session, rows] : sessions) {
      clusters.push_back(rows);
      std::vector<double> e;
      for (const auto* r : rows) e.push_back(r->error_deg);
      grip_planning.per_session.push_back(study::mean_sd(e));
    }
    const auto mean_error = [](const std::vector<const study::PlanningRow*>& rows) {
      std::vector<double> e;
      for (const auto* r : rows) e.push_back(r->error_deg);
      return study::mean_sd(e).mean;
    };
    grip_planning.mean_ci =
        study::bootstrap_95(std::vector<std::vector<study::Cluster<const study::PlanningRow*>>>{clusters}, mean_error, seed);
  }

  std::printf("\n== %d experiments (%d series x %d, early losses repeated), seed %llu, %d threads, %.0f s ==\n",
              experiments, series, per_series, static_cast<unsigned long long>(seed), threads, wall_s);
  if (st.design == Design::paired && (st.tuning_series > 0 || arms.size() > 2)) {
    std::printf("(the paper's table: the wide and planner arms on the %d test series; %zu runs in all)\n",
                series - st.tuning_series, all.size());
  }
  std::printf("%-44s %-22s %s\n", "figure", "ours", "paper");
  std::printf("%-44s %3d of %-15d %s\n", "tracking lost early, fixed zoom", arm_of(wide).early, arm_of(wide).runs,
              "11 of 71");
  std::printf("%-44s %3d of %-15d %s\n", "tracking lost early, zoom planning", arm_of(planner).early,
              arm_of(planner).runs, "2 of 62");
  std::printf("%-44s %3d of %-15d %s\n", "tracking lost late", late, experiments, "10 of 133");
  std::printf("%-44s %3d of %-15d %s\n", "final orientation within the grip limits", within, attempts, "105 of 120");
  std::printf("%-44s %3d of %-15d %s\n", "gripped and placed", gripped, experiments, "-");
  std::printf("%-44s %3d of %-15d %s\n", "object class classified correctly", class_correct, classified, "-");
  std::printf("%-44s %4.1f / %4.1f / %-9.1f %s\n", "pose classification error p50/p75/p90, deg", p(pose, 0.5),
              p(pose, 0.75), p(pose, 0.9), "7 / 12.5 / 18.7");
  std::printf("%-44s %5.2f / %-13.2f %s\n", "grip planning error mean / sd, deg", planning_stats.mean, planning_stats.sd,
              "-1.52 / 1.36");
  std::printf("%-44s %4.1f / %4.1f / %-9.1f %s\n", "final grip angle error p50/p75/p90, deg", p(grip_angle, 0.5),
              p(grip_angle, 0.75), p(grip_angle, 0.9), "9 / 15 / 23");
  std::printf("%-44s %5.1f / %-13.1f %s\n", "final grip position mean / sd, mm (ideal 80)", position_stats.mean,
              position_stats.sd, "Fig. 8: about 80");
  std::printf("%-44s %5.1f / %-13.1f %s\n", "distance estimation error mean / sd, mm", distance_stats.mean,
              distance_stats.sd, "Fig. 8: overestimated, grows with distance");
  std::printf("%-44s %.4f / %-12.4f %s\n", "3-D position RMS before classification, m", rms_fixed, rms_planned,
              "up to 42 % lower with zoom");
  std::printf("    (fixed zoom / zoom planning)\n");
  std::printf("per arm (%s design%s; 95 %% bootstrap intervals): early losses, late losses, 3-D error at the true "
              "surface point before classification over the runs not lost, median [IQR] (interval of the median), mm; "
              "the planner's error reduction against the arm\n",
              st.design_name(), st.tuning_series > 0 ? ", test series" : "");
  for (std::size_t k = 0; k < arms.size(); ++k) {
    const auto& arm = arms[k];
    char against[64] = "";
    if (int(k) != planner) {
      std::snprintf(against, sizeof against, "  planner %+.3f (%.3f to %.3f)", arm.error_reduction.value,
                    arm.error_reduction.ci.low, arm.error_reduction.ci.high);
    }
    std::printf("  %-18s %3d runs  early %2d (%.2f-%.2f)  late %2d (%.2f-%.2f)  error %6.1f [%.1f, %.1f] (%.1f-%.1f)%s\n",
                arm.name.c_str(), arm.runs, arm.early, arm.early_ci.low, arm.early_ci.high, arm.late, arm.late_ci.low,
                arm.late_ci.high, 1000.0 * arm.median, 1000.0 * arm.q25, 1000.0 * arm.q75, 1000.0 * arm.median_ci.low,
                1000.0 * arm.median_ci.high, against);
  }
  if (!tuned.empty()) {
    std::printf("best fixed focal length on the %d tuning series (median 3-D error, a lost run the worst):", st.tuning_series);
    for (const auto& t : tuned) std::printf(" %s %s", t.arm.c_str(), criterion_text(t.criterion).c_str());
    std::printf(" -> %s\n", arm_of(best_fixed).name.c_str());
  }
  for (const auto& claim : claims) {
    std::printf("claim %-24s %6.3f (%.3f to %.3f): %s\n", claim.name, claim.comparison.value, claim.comparison.ci.low,
                claim.comparison.ci.high, study::verdict(claim.comparison.ci, claim.comparison.enough));
  }
  if (grip_planning.sessions > 0) {
    std::printf("grip planning over %d sessions (%d poses, %d planned): error mean %.2f (%.2f to %.2f) sd %.2f deg, "
                "the shorter way round %d of %d, movement %.1f deg (sd %.1f); per session mean / sd:",
                grip_planning.sessions, grip_planning.poses, grip_planning.planned, grip_planning.error.mean,
                grip_planning.mean_ci.low, grip_planning.mean_ci.high, grip_planning.error.sd, grip_planning.closer,
                grip_planning.planned, grip_planning.movement.mean, grip_planning.movement.sd);
    for (const auto& m : grip_planning.per_session) std::printf(" %.2f/%.2f", m.mean, m.sd);
    std::printf("\n");
  }
  // Per object: its runs, grips, grips within its limits, pose error.
  struct ObjectFigures {
    int runs = 0, gripped = 0, attempts = 0, within = 0, class_correct = 0, classified = 0;
    std::vector<double> pose;
  };
  std::vector<ObjectFigures> per_object(objects.size());
  for (const auto& o : headline) {
    auto& f = per_object[o.experiment.object];
    const auto& object = objects[o.experiment.object];
    ++f.runs;
    if (o.success) ++f.gripped;
    if (std::isfinite(o.grip_angle_error_deg)) {
      ++f.attempts;
      if (std::abs(o.grip_angle_error_deg) <= as::core::rad_to_deg(object.grip_acceptance_rad)) ++f.within;
    }
    if (o.classified_class >= 0) {
      ++f.classified;
      if (o.classified_class == object.object_class) ++f.class_correct;
    }
    f.pose.push_back(o.pose_error_deg);
  }
  std::printf("per object: runs, gripped, orientation within its grip limits, class right, pose error p50 deg\n");
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const auto& f = per_object[k];
    std::printf("  %-8s %3d runs  %3d gripped  %3d of %3d within +-%.0f deg  class %3d of %3d  pose %5.1f\n",
                objects[k].name.c_str(), f.runs, f.gripped, f.within, f.attempts,
                as::core::rad_to_deg(objects[k].grip_acceptance_rad), f.class_correct, f.classified, p(f.pose, 0.5));
  }
  std::printf("distance estimation error by ground-truth distance:\n");
  for (double lo = 1.0; lo < 3.5; lo += 0.5) {
    std::vector<double> bin;
    for (const auto& o : headline) {
      if (o.true_distance_m >= lo && o.true_distance_m < lo + 0.5) bin.push_back(1000.0 * (o.measured_distance_m - o.true_distance_m));
    }
    const auto m = study::mean_sd(bin);
    if (m.n > 0) std::printf("  %.1f-%.1f m: %2d runs, error %6.1f mm (sd %.1f)\n", lo, lo + 0.5, m.n, m.mean, m.sd);
  }

  if (!json.empty()) {
    if (fs::path(json).has_parent_path()) fs::create_directories(fs::path(json).parent_path());
    cv::FileStorage fs(json, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
    if (!fs.isOpened()) {
      std::fprintf(stderr, "grip_experiment: cannot write %s\n", json.c_str());
      return 1;
    }
    fs << "experiments" << experiments << "seed" << int(seed) << "design" << st.design_name() << "series" << series
       << "per_series" << per_series << "tuning_series" << st.tuning_series << "threads" << threads;
    fs << "ideal" << "[";  // the parts of the world made ideal (--ideal)
    for (const auto& part : options.ideal_names) fs << part;
    fs << "]";
    fs << "without" << "[";  // our additions switched off (--without)
    for (const auto& part : options.without_names) fs << part;
    fs << "]";
    fs << "early_loss" << "{";
    write_count(fs, "fixed_zoom", arm_of(wide).early, arm_of(wide).runs);
    write_count(fs, "zoom_planning", arm_of(planner).early, arm_of(planner).runs);
    fs << "}";
    write_count(fs, "late_loss", late, experiments);
    write_count(fs, "grip_within_limits", within, attempts);
    write_count(fs, "gripped", gripped, experiments);
    write_count(fs, "knocked_over", knocked, experiments);
    write_count(fs, "class_correct", class_correct, classified);
    fs << "per_object" << "[";
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const auto& f = per_object[k];
      fs << "{" << "name" << objects[k].name << "runs" << f.runs << "gripped" << f.gripped;
      write_count(fs, "grip_within_limits", f.within, f.attempts);
      write_count(fs, "class_correct", f.class_correct, f.classified);
      fs << "pose_error_p50_deg" << p(f.pose, 0.5) << "}";
    }
    fs << "]";
    fs << "pose_error_deg" << "{" << "p50" << p(pose, 0.5) << "p75" << p(pose, 0.75) << "p90" << p(pose, 0.9) << "}";
    fs << "planning_error_deg" << "{" << "mean" << planning_stats.mean << "sd" << planning_stats.sd << "}";
    fs << "grip_angle_error_deg" << "{" << "p50" << p(grip_angle, 0.5) << "p75" << p(grip_angle, 0.75) << "p90"
       << p(grip_angle, 0.9) << "}";
    fs << "grip_position_mm" << "{" << "mean" << position_stats.mean << "sd" << position_stats.sd << "}";
    fs << "distance_error_mm" << "{" << "mean" << distance_stats.mean << "sd" << distance_stats.sd << "}";
    fs << "position_rms_m" << "{" << "fixed_zoom" << rms_fixed << "zoom_planning" << rms_planned << "}";
    const auto write_comparison = [&](const char* key, const Comparison& c) {
      fs << key << "{" << "value" << c.value << "ci95" << "[" << c.ci.low << c.ci.high << "]" << "verdict"
         << study::verdict(c.ci, c.enough) << "}";
    };
    // The zoom arms in `arms`, the arms that switch one of our additions off in `ablations`.
    for (const bool ablation : {false, true}) {
      fs << (ablation ? "ablations" : "arms") << "[";
      for (std::size_t k = 0; k < arms.size(); ++k) {
        if (arm_specs[k].ablation() != ablation) continue;
        const auto& arm = arms[k];
        fs << "{" << "name" << arm.name << "runs" << arm.runs;
        if (arm_specs[k].fixed()) fs << "focal_px" << (arm_specs[k].focal_px > 0.0 ? arm_specs[k].focal_px : world.robot.wide_focal_px);
        fs << "early_loss" << "{" << "count" << arm.early << "ci95" << "[" << arm.early_ci.low << arm.early_ci.high
           << "]" << "}";
        fs << "late_loss" << "{" << "count" << arm.late << "ci95" << "[" << arm.late_ci.low << arm.late_ci.high << "]"
           << "}";
        fs << "error_m" << "{" << "runs" << int(arm.errors.size()) << "median" << arm.median << "iqr" << "[" << arm.q25
           << arm.q75 << "]" << "ci95" << "[" << arm.median_ci.low << arm.median_ci.high << "]" << "}";
        write_count(fs, "gripped", arm.gripped, arm.runs);
        write_count(fs, "grip_within_limits", arm.within, arm.attempts);
        fs << "pose_error_p50_deg" << p(arm.pose, 0.5) << "grip_angle_error_p50_deg" << p(arm.grip_angle, 0.5);
        if (int(k) != planner) {
          fs << "planner" << "{";
          write_comparison("error_reduction", arm.error_reduction);
          write_comparison("early_loss_reduction", arm.early_drop);
          fs << "}";
        }
        fs << "}";
      }
      fs << "]";
    }
    fs << "best_fixed_zoom" << "{" << "arm" << arm_of(best_fixed).name << "focal_px"
       << (best_fixed >= 0 ? (arm_specs[std::size_t(best_fixed)].focal_px > 0.0 ? arm_specs[std::size_t(best_fixed)].focal_px
                                                                               : world.robot.wide_focal_px)
                           : not_measured)
       << "tuning_series" << st.tuning_series << "tuning_seeds" << "[";  // the series (1-based), seeded (seed, series)
    for (int s = 0; s < st.tuning_series; ++s) fs << s + 1;
    fs << "]" << "criterion" << "median 3-D error at the true surface point over the tuning runs, a lost run the worst"
       << "tuning" << "[";
    for (const auto& t : tuned) {
      fs << "{" << "arm" << t.arm << "median_m" << (lost_criterion(t.criterion) ? not_measured : t.criterion)
         << "lost" << int(lost_criterion(t.criterion)) << "}";
    }
    fs << "]" << "}";
    fs << "claims" << "{";
    for (const auto& claim : claims) write_comparison(claim.name, claim.comparison);
    fs << "}";
    fs << "grip_planning" << "{" << "sessions" << grip_planning.sessions << "poses" << grip_planning.poses << "planned"
       << grip_planning.planned << "mean_deg" << grip_planning.error.mean << "sd_deg" << grip_planning.error.sd
       << "ci95" << "[" << grip_planning.mean_ci.low << grip_planning.mean_ci.high << "]" << "closer_side_share"
       << (grip_planning.planned > 0 ? double(grip_planning.closer) / grip_planning.planned : not_measured)
       << "movement_deg" << grip_planning.movement.mean << "per_session" << "[";
    for (const auto& m : grip_planning.per_session) fs << "{" << "mean_deg" << m.mean << "sd_deg" << m.sd << "}";
    fs << "]" << "}";
    fs << "training_s" << training_s << "wall_s" << wall_s;
    auto zoomed = parameters;
    zoomed.vision.zoom_planning = true;
    write_world(fs, world, objects, demo::operator_parameters(zoomed, ideal.click), ideal.judge_parameters());
    fs.release();
    json_nulls(json);
    std::printf("figures written to %s\n", json.c_str());
  }
  if (!out.empty()) {
    fs::create_directories(out);
    std::ofstream csv(out + "/experiments.csv");
    study::write_outcomes(csv, all, object_names, st.arm_names);
    if (!planning_rows.empty()) {
      std::ofstream planning_csv(out + "/planning.csv");
      study::write_planning(planning_csv, planning_rows, object_names);
    }
    std::printf("experiments.csv written to %s; the figures: /usr/bin/python3 examples/python/plot_figures.py "
                "experiment %s/experiments.csv --out %s/figure8.png (with --json: study FIGURES.json "
                "%s/experiments.csv --out DIR)\n", out.c_str(), out.c_str(), out.c_str(), out.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("grip_experiment", [&] { return run(argc, argv); });
}
