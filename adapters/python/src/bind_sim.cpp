// activesense.hw, activesense.sim and activesense.task: the simulated robot (frames as numpy
// arrays, device commands, ground truth) and the gripping task run on it from Python with a
// per-frame callback. Built with the sim component only; hw and task are bound as far as a
// simulated run uses them.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/grip/policy.hpp"
#include "activesense/hw/base.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/lens.hpp"
#include "activesense/hw/status.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/object_catalogue.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/sim/rating_oracle.hpp"
#include "activesense/sim/turntable_training.hpp"
#include "activesense/sim/world.hpp"
#include "activesense/task/gripping_task.hpp"
#include "activesense/task/phase.hpp"
#include "activesense/task/task_report.hpp"
#include "activesense/task/training_session.hpp"
#include "bindings.hpp"
#include "numpy_image.hpp"

namespace activesense::python {

namespace {

// The gripping task with the simulated robot it drives (held alive by the Python object).
struct SimGrippingTask {
  sim::SimRobot* robot;
  std::unique_ptr<task::GrippingTask> task;

  // Runs `what` with the GIL released; an exception (the callback's) stops the base first.
  template <typename What>
  auto unlocked(What what) {
    try {
      py::gil_scoped_release released;
      return what(*task);
    } catch (...) {
      robot->base().stop();
      throw;
    }
  }
};

// A Python callable for a C++ callback: shared, so that copies of the std::function never touch
// the Python reference without the GIL, and released with the GIL held.
std::shared_ptr<py::object> held_callable(const py::object& callable, const char* what) {
  if (!PyCallable_Check(callable.ptr())) throw py::type_error(std::string(what) + " must be callable");
  return std::shared_ptr<py::object>(new py::object(callable), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
}

std::chrono::nanoseconds timeout_from(double seconds) {
  core::require(seconds > 0.0 && seconds < 3600.0, "timeout_s", seconds, "must lie in (0, 3600) seconds");
  return std::chrono::nanoseconds(std::int64_t(seconds * 1e9));
}

void bind_hw(py::module_& m) {
  using namespace hw;
  py::enum_<DeviceStatus>(m, "DeviceStatus", "The outcome of a device call.")
      .value("ok", DeviceStatus::ok)
      .value("timeout", DeviceStatus::timeout)
      .value("fault", DeviceStatus::fault)
      .value("not_active", DeviceStatus::not_active)
      .value("invalid_argument", DeviceStatus::invalid_argument)
      .value("invalid_reading", DeviceStatus::invalid_reading)
      .value("end_of_stream", DeviceStatus::end_of_stream)
      .value("unsupported", DeviceStatus::unsupported)
      .value("too_old", DeviceStatus::too_old)
      .value("not_yet", DeviceStatus::not_yet);
  py::class_<Pose2>(m, "Pose2", "A planar pose: x, y in metres, yaw in radians.")
      .def(py::init([](double x_m, double y_m, double yaw_rad) { return Pose2{x_m, y_m, yaw_rad}; }),
           py::arg("x_m") = 0.0, py::arg("y_m") = 0.0, py::arg("yaw_rad") = 0.0)
      .def_readwrite("x_m", &Pose2::x_m)
      .def_readwrite("y_m", &Pose2::y_m)
      .def_readwrite("yaw_rad", &Pose2::yaw_rad);
  py::class_<BaseVelocity>(m, "BaseVelocity", "A base velocity in the base frame: m/s and rad/s.")
      .def(py::init([](double vx_m_s, double vy_m_s, double omega_rad_s) {
             return BaseVelocity{vx_m_s, vy_m_s, omega_rad_s};
           }),
           py::arg("vx_m_s") = 0.0, py::arg("vy_m_s") = 0.0, py::arg("omega_rad_s") = 0.0)
      .def_readwrite("vx_m_s", &BaseVelocity::vx_m_s)
      .def_readwrite("vy_m_s", &BaseVelocity::vy_m_s)
      .def_readwrite("omega_rad_s", &BaseVelocity::omega_rad_s);
  py::class_<HeadSpeeds>(m, "HeadSpeeds", "Joint speeds for a head command, rad/s; zero means the device's default speed.")
      .def(py::init([](double tilt_rad_s, double vergence_rad_s) { return HeadSpeeds{tilt_rad_s, vergence_rad_s}; }),
           py::arg("tilt_rad_s") = 0.0, py::arg("vergence_rad_s") = 0.0)
      .def_readwrite("tilt_rad_s", &HeadSpeeds::tilt_rad_s)
      .def_readwrite("vergence_rad_s", &HeadSpeeds::vergence_rad_s);
  py::class_<LensState>(m, "LensState", "A lens' motor position and the intrinsics in force.")
      .def_readonly("position", &LensState::position)
      .def_readonly("intrinsics", &LensState::intrinsics)
      .def_readonly("moving", &LensState::moving)
      .def_property_readonly("stamp_ns", [](const LensState& s) { return s.stamp.ns(); });
  py::class_<StereoFrame>(m, "StereoFrame",
                          "Both images (numpy uint8 arrays, sharing the frame's buffers), the left image's stamp "
                          "(ns), the joint angles and the lenses' states at capture.")
      .def_property_readonly("left", [](const StereoFrame& f) { return to_numpy(f.left); })
      .def_property_readonly("right", [](const StereoFrame& f) { return to_numpy(f.right); })
      .def_property_readonly("stamp_ns", [](const StereoFrame& f) { return f.stamp.ns(); })
      .def_readonly("sequence", &StereoFrame::sequence)
      .def_readonly("joints", &StereoFrame::joints)
      .def_readonly("left_lens", &StereoFrame::left_lens)
      .def_readonly("right_lens", &StereoFrame::right_lens)
      .def("cameras", &StereoFrame::cameras, py::arg("head"), "Both cameras' poses and intrinsics at capture.");
}

void bind_simulation(py::module_& m) {
  using namespace sim;
  py::enum_<LabelDesign>(m, "LabelDesign", "What is printed around the object's side.")
      .value("printed", LabelDesign::printed)
      .value("banded", LabelDesign::banded)
      .value("plain", LabelDesign::plain);
  py::class_<ObjectParameters>(m, "ObjectParameters",
                               "The object on the stand: its class, shape, label and grippable poses; "
                               "ObjectParameters(field=value, ...), or sim.object_named(name).")
      .def(keyword_init<ObjectParameters>())
      .def_readwrite("name", &ObjectParameters::name)
      .def_readwrite("object_class", &ObjectParameters::object_class, "the class the classifier learns it as")
      .def_readwrite("semi_axis_x_m", &ObjectParameters::semi_axis_x_m)
      .def_readwrite("semi_axis_y_m", &ObjectParameters::semi_axis_y_m)
      .def_readwrite("height_m", &ObjectParameters::height_m)
      .def_readwrite("stand_height_m", &ObjectParameters::stand_height_m)
      .def_readwrite("grip_poses_rad", &ObjectParameters::grip_poses_rad)
      .def_readwrite("grip_acceptance_rad", &ObjectParameters::grip_acceptance_rad)
      .def_readwrite("symmetry", &ObjectParameters::symmetry, "it looks alike after every turn of 2 pi / symmetry")
      .def_readwrite("label", &ObjectParameters::label)
      .def("validate", &ObjectParameters::validate);
  m.def("object_catalogue", &object_catalogue, "The world's objects (bottle, can, flask), in class order.");
  m.def("object_named", &object_named, py::arg("name"), "The catalogue's object of that name.");
  py::class_<WorldParameters>(m, "WorldParameters",
                              "The simulated world: seed, the base's start pose and the object's pose (the object, "
                              "robot and rendering keep their defaults); WorldParameters(field=value, ...).")
      .def(keyword_init<WorldParameters>())
      .def_readwrite("seed", &WorldParameters::seed)
      .def_readwrite("robot_start", &WorldParameters::robot_start, "the base's pose in the world at t = 0 (hw.Pose2)")
      .def_readwrite("object_pose", &WorldParameters::object_pose, "the object's axis and yaw in the world (hw.Pose2)")
      .def_readwrite("object", &WorldParameters::object, "the object on the stand (sim.ObjectParameters)")
      .def_property(
          "ideal_light",
          [](const WorldParameters& w) {
            return w.lighting.sources.size() == 1 && w.lighting.sources[0].kind == LightSource::Kind::camera &&
                   !(w.render.auto_exposure.time_constant_s > 0.0);
          },
          [](WorldParameters& w, bool ideal) {
            w.lighting = ideal ? LightingParameters::headlight() : LightingParameters{};
            w.render.auto_exposure = ideal ? AutoExposure::fixed() : AutoExposure{};
          },
          "True: a headlight on each camera at a fixed exposure (the ideal world, --ideal light); False: the room's "
          "lamps and window, shadows, highlights and auto-exposure (the default)")
      .def_property(
          "ideal_bodies", [](const WorldParameters& w) { return !w.body.visible && !w.body.collisions; },
          [](WorldParameters& w, bool ideal) { w.body = ideal ? BodyParameters::ideal() : BodyParameters{}; },
          "True: no gripper in the images and no collisions (--ideal bodies); False: the gripper drawn, the base "
          "stopped by the stand and the object, a fast contact knocking the object over (the default)");
  py::class_<GroundTruth>(m, "GroundTruth", "Ground truth for evaluation only (the algorithms never see it).")
      .def_property_readonly("stamp_ns", [](const GroundTruth& t) { return t.stamp.ns(); })
      .def_readonly("robot", &GroundTruth::robot, "the base in the world (hw.Pose2)")
      .def_readonly("object_world", &GroundTruth::object_world, "the object's centre in the world, m")
      .def_readonly("object_in_head", &GroundTruth::object_in_head, "the object's centre in the head frame, m")
      .def_readonly("object_pose_rad", &GroundTruth::object_pose_rad)
      .def_readonly("gripper_pose_rad", &GroundTruth::gripper_pose_rad)
      .def_readonly("grip_angle_error_rad", &GroundTruth::grip_angle_error_rad)
      .def_readonly("joints", &GroundTruth::joints)
      .def_readonly("focal_px", &GroundTruth::focal_px, "true focal lengths, left and right, pixels")
      .def_readonly("holding", &GroundTruth::holding)
      .def_readonly("grip_position_m", &GroundTruth::grip_position_m)
      .def_readonly("knocked_over", &GroundTruth::knocked_over, "the robot knocked the object off its stand")
      .def_readonly("blocked_steps", &GroundTruth::blocked_steps, "the steps in which the stand or object stopped the base");

  py::class_<SimRobot>(m, "SimRobot",
                       "The simulated robot: stereo head with zoom lenses, base and gripper in the simulated world. "
                       "Device calls take timeout_s (seconds) and return an hw.DeviceStatus. Not thread-safe.")
      .def(py::init<const WorldParameters&>(), py::arg("parameters") = WorldParameters{})
      .def(
          "grab",
          [](SimRobot& r, double timeout_s) {
            hw::StereoFrame frame;
            hw::DeviceStatus status;
            {
              py::gil_scoped_release unlocked;
              status = r.rig().grab(frame, timeout_from(timeout_s));
            }
            return py::make_tuple(status, frame);
          },
          py::arg("timeout_s") = 0.2, "The next stereo frame: (status, StereoFrame); renders it (GIL released).")
      .def("truth", [](SimRobot& r) { return r.world().truth(); })
      .def("head", [](SimRobot& r) { return r.head().geometry(); }, "The head's geometry (geometry.StereoHead).")
      .def("lens_calibration",
           [](SimRobot& r, geometry::Side side) {
             return side == geometry::Side::left ? r.left_lens().calibration() : r.right_lens().calibration();
           },
           py::arg("side"), "A lens' calibration (geometry.ZoomLensModel).")
      .def(
          "command_base",
          [](SimRobot& r, const hw::BaseVelocity& v, double timeout_s) {
            return r.base().command_velocity(v, timeout_from(timeout_s));
          },
          py::arg("velocity"), py::arg("timeout_s") = 0.2)
      .def("stop_base", [](SimRobot& r) { return r.base().stop(); })
      .def(
          "command_head",
          [](SimRobot& r, const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds, double timeout_s) {
            return r.head().command(goal, speeds, timeout_from(timeout_s));
          },
          py::arg("goal"), py::arg("speeds") = hw::HeadSpeeds{}, py::arg("timeout_s") = 0.2)
      .def(
          "command_lens",
          [](SimRobot& r, geometry::Side side, double position, double timeout_s) {
            auto& lens = side == geometry::Side::left ? r.left_lens() : r.right_lens();
            return lens.command_position(position, timeout_from(timeout_s));
          },
          py::arg("side"), py::arg("position"), py::arg("timeout_s") = 0.2, "A lens' motor position (lens units).")
      .def("open_gripper", [](SimRobot& r, double t) { return r.gripper().open(timeout_from(t)); },
           py::arg("timeout_s") = 0.2)
      .def("close_gripper", [](SimRobot& r, double t) { return r.gripper().close(timeout_from(t)); },
           py::arg("timeout_s") = 0.2);

  py::class_<std::mt19937_64>(m, "Generator",
                              "A seeded random generator (std::mt19937_64), passed to what draws random numbers.")
      .def(py::init<std::uint64_t>(), py::arg("seed"));
  py::class_<RatingOracleParameters>(m, "RatingOracleParameters",
                                     "How the judge rates (section 3.1); RatingOracleParameters(field=value).")
      .def(keyword_init<RatingOracleParameters>())
      .def_static("ideal", &RatingOracleParameters::ideal, "no noise, no bias, no wrong ratings")
      .def_readwrite("width_rad", &RatingOracleParameters::width_rad,
                     "how fast the rating falls off the grip direction, rad")
      .def_readwrite("noise_sd", &RatingOracleParameters::noise_sd, "the judge's instability per rating, points")
      .def_readwrite("rating_bias_sd", &RatingOracleParameters::rating_bias_sd, "per session, rating points")
      .def_readwrite("angle_bias_sd_rad", &RatingOracleParameters::angle_bias_sd_rad, "per session, rad")
      .def_readwrite("wrong_rating_probability", &RatingOracleParameters::wrong_rating_probability,
                     "a rating that has nothing to do with the trial")
      .def("validate", &RatingOracleParameters::validate);
  py::class_<RatingOracle>(m, "RatingOracle",
                           "The judge of one grip-training session (section 3.1): 10 exp(-(e - b_a)^2 / (2 width^2)) "
                           "+ b_r of the true grip angle error e plus noise, rounded to 0..10, the session's biases "
                           "drawn from `generator` at construction, a few wrong ratings.")
      .def(py::init([](const RatingOracleParameters& parameters, std::mt19937_64& generator) {
             return RatingOracle(parameters, generator);
           }),
           py::arg("parameters") = RatingOracleParameters{}, py::arg("generator"))
      .def("parameters", &RatingOracle::parameters)
      .def_property_readonly("rating_bias", &RatingOracle::rating_bias)
      .def_property_readonly("angle_bias_rad", &RatingOracle::angle_bias_rad)
      .def(
          "rate", [](const RatingOracle& o, SimRobot& robot, std::mt19937_64& generator) {
            return o.rate(robot.world(), generator);
          },
          py::arg("robot"), py::arg("generator"), "The rating of the robot's current position around the object.");

  py::class_<TurntableTraining>(m, "TurntableTraining",
                                "Where the classifier's turntable views are rendered; TurntableTraining(field=value).")
      .def(keyword_init<TurntableTraining>())
      .def_readwrite("distance_m", &TurntableTraining::distance_m, "camera to the object's axis, horizontally, m")
      .def_readwrite("focal_px", &TurntableTraining::focal_px, "pixels")
      .def_readwrite("step_deg", &TurntableTraining::step_deg, "one pose every step_deg degrees")
      .def_readwrite("region_px", &TurntableTraining::region_px, "the square region kept, pixels")
      .def_readwrite("table_yaws_deg", &TurntableTraining::table_yaws_deg, "the turntable's places (backgrounds)")
      .def_readwrite("gains", &TurntableTraining::gains, "lighting gains per view")
      .def_readwrite("objects", &TurntableTraining::objects,
                     "the objects put on the table, each as its class (empty: the world's object)")
      .def("validate", &TurntableTraining::validate);
  m.def("turntable_views", &turntable_views, py::arg("world_parameters"), py::arg("training") = TurntableTraining{},
        py::call_guard<py::gil_scoped_release>(),
        "The turntable views of the training's objects (or the world's), classify.TrainingView with their classes.");

  py::class_<OperatorParameters>(m, "OperatorParameters",
                                 "The simulated operator who points the head and marks the target; "
                                 "OperatorParameters(field=value, ...).")
      .def(keyword_init<OperatorParameters>())
      .def_readwrite("focal_px", &OperatorParameters::focal_px,
                     "the focal length both lenses go to before selecting (None: zoom to object_width_px)")
      .def_readwrite("object_width_px", &OperatorParameters::object_width_px)
      .def_readwrite("object_width_m", &OperatorParameters::object_width_m)
      .def_readwrite("template_footprint_m", &OperatorParameters::template_footprint_m)
      .def_readwrite("min_region_px", &OperatorParameters::min_region_px)
      .def_readwrite("max_region_px", &OperatorParameters::max_region_px)
      .def_readwrite("settle_frames", &OperatorParameters::settle_frames)
      .def("validate", &OperatorParameters::validate);
}

void bind_task(py::module_& m) {
  using namespace task;
  auto phase = py::enum_<Phase>(m, "Phase", "The phases of the gripping task (Fig. 6).");
  py::class_<JudgeAnswer>(m, "JudgeAnswer",
                          "A judge's answer when asked for a trial's rating (section 3.1): rated, pending or stopped.")
      .def_static("rated", &JudgeAnswer::rated, py::arg("rating"), "the trial's rating, 0..10")
      .def_static("pending", &JudgeAnswer::pending, "not yet: ask again on the next frame")
      .def_static("stopped", &JudgeAnswer::stopped, "end the session")
      .def_property_readonly("rating", [](const JudgeAnswer& a) { return a.rating; })
      .def_property_readonly("kind", [](const JudgeAnswer& a) {
        return a.kind == JudgeAnswer::Kind::rated ? "rated" : a.kind == JudgeAnswer::Kind::pending ? "pending" : "stopped";
      });
  for (Phase p : {Phase::select_target, Phase::approach, Phase::measure, Phase::classify, Phase::plan_grip,
                  Phase::circle, Phase::locate, Phase::final_approach, Phase::grip, Phase::lift, Phase::back_off,
                  Phase::place, Phase::explore, Phase::rate, Phase::done, Phase::failed}) {
    phase.value(to_string(p), p);
  }
  auto target = py::enum_<TargetStatus>(m, "TargetStatus", "What updated the target filter in a frame.");
  for (TargetStatus s : {TargetStatus::not_initialised, TargetStatus::stereo, TargetStatus::mono,
                         TargetStatus::coasting, TargetStatus::lost}) {
    target.value(to_string(s), s);
  }

  py::class_<FrameRecord>(m, "FrameRecord", "One frame of a run, as the task saw it.")
      .def_property_readonly("stamp_ns", [](const FrameRecord& r) { return r.stamp.ns(); })
      .def_readonly("phase", &FrameRecord::phase)
      .def_readonly("target", &FrameRecord::target)
      .def_readonly("position", &FrameRecord::position, "the tracked point, head frame, m")
      .def_readonly("position_sd_m", &FrameRecord::position_sd_m, "sqrt(trace P_position), m")
      .def_readonly("distance_m", &FrameRecord::distance_m, "head to axis, horizontally, m")
      .def_readonly("focal_left_px", &FrameRecord::focal_left_px)
      .def_readonly("focal_right_px", &FrameRecord::focal_right_px)
      .def_readonly("odometry", &FrameRecord::odometry, "hw.Pose2")
      .def_readonly("image_position", &FrameRecord::image_position, "the target in the left and right image, pixels")
      .def_readonly("tracking", &FrameRecord::tracking, "whether each camera's tracker follows the target")
      .def_readonly("template_px", &FrameRecord::template_px)
      .def_readonly("relocated", &FrameRecord::relocated,
                    "this frame moved the tracked point (the pose search, the circle's recentring); position is from before");
  py::class_<TaskReport>(m, "TaskReport", "The outcome of a run.")
      .def_readonly("success", &TaskReport::success)
      .def_readonly("last_phase", &TaskReport::last_phase)
      .def_readonly("classified_pose_rad", &TaskReport::classified_pose_rad, "relative to the base's heading")
      .def_readonly("object_class", &TaskReport::object_class)
      .def_readonly("planned_action_rad", &TaskReport::planned_action_rad, "the policy's, in [0, 2 pi)")
      .def_readonly("circled_rad", &TaskReport::circled_rad)
      .def_readonly("frames", &TaskReport::frames)
      .def_readonly("training", &TaskReport::training, "the training session's trials (grip.GripStep)")
      .def("failure_message", &TaskReport::failure_message, "The failure's sentence, empty when there is none.")
      .def("target_lost", &TaskReport::target_lost);

  // Fields bound by name: the top-level ones; the parts' parameters keep their defaults.
  using P = GrippingTaskParameters;
  py::class_<P>(m, "GrippingTaskParameters",
                "Parameters of the gripping task (lengths m, angles rad, times s); GrippingTaskParameters(field=value).")
      .def(keyword_init<P>())
      .def_readwrite("head_in_base_m", &P::head_in_base_m, "the head frame's origin on the base, m")
      .def_readwrite("object_radius_m", &P::object_radius_m, "from the tracked surface to the object's axis, m")
      .def_readwrite("classification_distance_m", &P::classification_distance_m, "head to axis, horizontally, m")
      .def_readwrite("classifier_focal_px", &P::classifier_focal_px, "the left focal length the classifier was trained at")
      .def_readwrite("classifier_focal_tolerance", &P::classifier_focal_tolerance, "a fraction of it")
      .def_readwrite("locate_tolerance_rad", &P::locate_tolerance_rad)
      .def_readwrite("locate_after_circling", &P::locate_after_circling,
                     "ours: the locate phase after circling; off: circle, then the final approach")
      .def_readwrite("recentre_while_circling", &P::recentre_while_circling, "ours: the templates re-taken while circling")
      .def_readwrite("recentre_every_frames", &P::recentre_every_frames)
      .def_readwrite("confirm_relocation", &P::confirm_relocation,
                     "ours: relocations only where the right image confirms the object's range")
      .def_readwrite("confirm_range_m", &P::confirm_range_m, "within this of the expected range, m")
      .def_readwrite("keep_selected_height", &P::keep_selected_height, "ours: relocations at the selection's height")
      .def_readwrite("turn_with_object", &P::turn_with_object,
                     "ours: the circle's recentring with the tracked point turned with the object")
      .def_readwrite("back_off_m", &P::back_off_m)
      .def_readwrite("measure_pause_s", &P::measure_pause_s, "> 0: the measure phase")
      .def_readwrite("phase_timeout_s", &P::phase_timeout_s)
      .def_property(
          "device_timeout_s", [](const P& p) { return std::chrono::duration<double>(p.device_timeout).count(); },
          [](P& p, double seconds) { p.device_timeout = timeout_from(seconds); }, "seconds")
      .def("validate", &P::validate);

  py::class_<SimGrippingTask>(m, "GrippingTask",
                               "The gripping task (section 2.3, Fig. 6) on the simulated robot, the operator of "
                               "sim selecting the target. Keeps the robot and the classifier alive. Not thread-safe.")
      .def(py::init([](sim::SimRobot& robot, const classify::WaveletPoseClassifier& classifier,
                       grip::GripPolicy<double> policy, const sim::OperatorParameters& operator_parameters,
                       const GrippingTaskParameters& parameters) {
             return SimGrippingTask{
                 &robot, std::make_unique<GrippingTask>(TaskDevices{robot.rig(), robot.base(), robot.gripper()},
                                                        classifier, std::move(policy),
                                                        sim::operator_selection(robot, operator_parameters),
                                                        parameters)};
           }),
           py::arg("robot"), py::arg("classifier"), py::arg("policy"),
           py::arg("operator_parameters") = sim::OperatorParameters{},
           py::arg("parameters") = GrippingTaskParameters{}, py::keep_alive<1, 2>(), py::keep_alive<1, 3>(),
           "Raises InvalidArgument for parameters out of range.")
      .def_static(
          "training_session",
          [](sim::SimRobot& robot, const classify::WaveletPoseClassifier& classifier, int trials,
             const py::object& judge, std::uint64_t seed, const sim::OperatorParameters& operator_parameters,
             const GrippingTaskParameters& parameters) {
            auto held = held_callable(judge, "judge");
            Judge rating = [held](int trial) {
              py::gil_scoped_acquire gil;
              const py::object r = (*held)(trial);
              if (py::isinstance<JudgeAnswer>(r)) return r.cast<JudgeAnswer>();
              return JudgeAnswer::rated(r.cast<int>());
            };
            return SimGrippingTask{
                &robot, std::make_unique<GrippingTask>(TaskDevices{robot.rig(), robot.base(), robot.gripper()},
                                                       classifier, TrainingSession(trials, std::move(rating), seed),
                                                       sim::operator_selection(robot, operator_parameters),
                                                       parameters)};
          },
          py::arg("robot"), py::arg("classifier"), py::arg("trials"), py::arg("judge"), py::arg("seed"),
          py::arg("operator_parameters") = sim::OperatorParameters{}, py::arg("parameters") = GrippingTaskParameters{},
          py::keep_alive<0, 1>(), py::keep_alive<0, 2>(),
          "A grip-training session (section 3.1) of `trials` trials: judge(trial) is asked on every frame of the "
          "rate phase until it answers: an int 0..10 (or JudgeAnswer.rated) rates trial `trial` (1, 2, ...), "
          "JudgeAnswer.pending() asks again on the next frame (the robot stands, tracking), JudgeAnswer.stopped() "
          "ends the session; the report's training holds the trials (grip.learn_from_trials).")
      .def_property(
          "on_frame", [](const SimGrippingTask& t) { return bool(t.task->on_frame); },
          [](SimGrippingTask& t, const py::object& callback) {
            if (callback.is_none()) {
              t.task->on_frame = nullptr;
              return;
            }
            auto held = held_callable(callback, "on_frame");
            t.task->on_frame = [held](const FrameRecord& record, const hw::StereoFrame& frame) {
              py::gil_scoped_acquire gil;
              (*held)(record, frame);
            };
          },
          "A callable(FrameRecord, hw.StereoFrame) called after every frame (None: no callback); reading it says "
          "whether one is set. An exception it raises ends run() or step() with that exception, the base stopped.")
      .def("phase", [](const SimGrippingTask& t) { return t.task->phase(); })
      .def("report", [](const SimGrippingTask& t) { return t.task->report(); })
      .def(
          "step", [](SimGrippingTask& t) { return t.unlocked([](GrippingTask& g) { return g.step(); }); },
          "One frame (GIL released); False once the run has ended.")
      .def(
          "run",
          [](SimGrippingTask& t, int max_frames) {
            return t.unlocked([max_frames](GrippingTask& g) { return TaskReport(g.run(max_frames)); });
          },
          py::arg("max_frames") = 100000,
          "Runs until done or failed (or max_frames) with the GIL released; the base is stopped at the end.");
}

}  // namespace

void bind_sim(py::module_& hw, py::module_& sim, py::module_& task) {
  bind_hw(hw);
  bind_simulation(sim);
  bind_task(task);
}

}  // namespace activesense::python
