#include "activesense/sim/operator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "activesense/core/check.hpp"

namespace activesense::sim {
namespace {

// What the left image shows of the object: where its centre appears and how wide it is, in
// pixels (from the true camera, with its distortion).
struct Appearance {
  Eigen::Vector2d centre_px;
  double width_px = 0.0;
};

std::optional<Appearance> appearance(const World& world, int camera) {
  const GroundTruth t = world.truth();
  const auto& view = t.cameras[std::size_t(camera)];
  const WorldCamera lens{Eigen::Isometry3d::Identity(), view.intrinsics, t.distortion_k1[std::size_t(camera)]};
  const Eigen::Isometry3d camera_from_head = view.head_from_camera.inverse();
  const Eigen::Vector3d centre = camera_from_head * t.object_in_head;
  if (!(centre.z() > 0.05)) return std::nullopt;
  // The object's width across the line of sight (its wider extent, as a person reads it).
  const double half = std::max(world.parameters().object.semi_axis_x_m, world.parameters().object.semi_axis_y_m);
  const Eigen::Vector3d across = camera_from_head.linear() *
                                 Eigen::Vector3d(-t.object_in_head.y(), t.object_in_head.x(), 0.0).normalized();
  Appearance a;
  a.centre_px = lens.pixel(centre);
  a.width_px = (lens.pixel(centre + half * across) - lens.pixel(centre - half * across)).norm();
  return a;
}

}  // namespace

void OperatorParameters::validate() const {
  if (focal_px) core::require_positive("focal_px", *focal_px);
  core::require_positive("object_width_px", object_width_px);
  core::require_positive("object_width_m", object_width_m);
  core::require_positive("template_footprint_m", template_footprint_m);
  core::require(min_region_px >= 1 && min_region_px <= max_region_px, "min_region_px", min_region_px,
                "must be in [1, max_region_px]");
  core::require(centring_steps >= 0 && centring_steps <= 20, "centring_steps", centring_steps, "must be in [0, 20]");
  core::require(settle_frames >= 0, "settle_frames", settle_frames, "must not be negative");
  core::require(zoom_settle_frames >= 0, "zoom_settle_frames", zoom_settle_frames, "must not be negative");
  core::require(std::isfinite(click_position_sd_px) && click_position_sd_px >= 0.0, "click_position_sd_px",
                click_position_sd_px, "must be finite and non-negative");
  core::require(std::isfinite(click_size_sd) && click_size_sd >= 0.0 && click_size_sd < 0.5, "click_size_sd",
                click_size_sd, "must be in [0, 0.5)");
}

RegionSelector operator_selection(SimRobot& robot, const OperatorParameters& parameters) {
  using namespace std::chrono_literals;
  parameters.validate();
  auto& world = robot.world();
  hw::Frame frame;
  const auto settle = [&](int frames) {
    for (int i = 0; i < frames; ++i) robot.left_camera().grab(frame, 10ms);
  };
  // Look and turn: the object's offset from each image's centre, turned into angles with the
  // nominal lens calibration, added to the head's reading.
  for (int step = 0; step < parameters.centring_steps; ++step) {
    const auto left = appearance(world, 0), right = appearance(world, 1);
    hw::HeadState head;
    if (!left || !right || robot.head().read_state(head, hw::ReadingTime::latest(), 10ms) != hw::DeviceStatus::ok) {
      break;
    }
    const auto kl = world.lens_model(geometry::Side::left).intrinsics(world.lens_position(geometry::Side::left));
    const auto kr = world.lens_model(geometry::Side::right).intrinsics(world.lens_position(geometry::Side::right));
    auto goal = head.joints;
    goal.tilt_rad += std::atan((left->centre_px.y() - kl.cy) / kl.fy);  // positive tilt looks down
    goal.vergence_left_rad -= std::atan((left->centre_px.x() - kl.cx) / kl.fx);
    goal.vergence_right_rad -= std::atan((right->centre_px.x() - kr.cx) / kr.fx);
    robot.head().command(goal, {}, 10ms);
    settle(parameters.settle_frames);
  }
  // One click's error, drawn from the world's seed.
  std::mt19937_64 rng(world.parameters().seed ^ 0x6f70657261746f72ULL);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double size_factor = std::max(0.5, 1.0 + parameters.click_size_sd * unit(rng));
  const Eigen::Vector2d offset(parameters.click_position_sd_px * unit(rng), parameters.click_position_sd_px * unit(rng));
  // Zoom by the width seen (read with the click's size error), at the wide lens as it is now.
  const auto seen = appearance(world, 0);
  const double width_seen = seen ? seen->width_px * size_factor : 0.0;
  const auto& lens = world.lens_model(geometry::Side::left);
  const double focal_now = lens.intrinsics(world.lens_position(geometry::Side::left)).fx;
  const double focal = parameters.focal_px.value_or(
      width_seen > 0.0 ? std::clamp(focal_now * parameters.object_width_px / width_seen, lens.min_focal_px(),
                                    lens.max_focal_px())
                       : focal_now);
  robot.left_lens().command_focal_length(focal, 10ms);
  robot.right_lens().command_focal_length(focal, 10ms);
  settle(parameters.zoom_settle_frames);
  const double footprint = parameters.template_footprint_m / parameters.object_width_m;
  const double min_size = parameters.min_region_px, max_size = parameters.max_region_px;
  return [&robot, footprint, min_size, max_size, size_factor, offset](const hw::StereoFrame&) -> std::optional<cv::Rect2d> {
    const auto a = appearance(robot.world(), 0);
    if (!a) return std::nullopt;
    const double size = std::clamp(std::round(footprint * a->width_px * size_factor), min_size, max_size);
    const Eigen::Vector2d centre = a->centre_px + offset;
    return cv::Rect2d(centre.x() - 0.5 * (size - 1.0), centre.y() - 0.5 * (size - 1.0), size, size);
  };
}

}  // namespace activesense::sim
