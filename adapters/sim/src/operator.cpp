#include "activesense/sim/operator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "activesense/core/check.hpp"
#include "activesense/geometry/projection.hpp"

namespace activesense::sim {

void OperatorParameters::validate() const {
  if (focal_px) core::require_positive("focal_px", *focal_px);
  core::require_positive("object_width_px", object_width_px);
  core::require_positive("object_width_m", object_width_m);
  core::require_positive("template_footprint_m", template_footprint_m);
  core::require(min_region_px >= 1 && min_region_px <= max_region_px, "min_region_px", min_region_px,
                "must be in [1, max_region_px]");
  core::require(settle_frames >= 0, "settle_frames", settle_frames, "must not be negative");
}

RegionSelector operator_selection(SimRobot& robot, const OperatorParameters& parameters) {
  using namespace std::chrono_literals;
  parameters.validate();
  auto& world = robot.world();
  const auto truth = world.truth();
  robot.head().command(world.head_model().fixate(truth.object_in_head).joints, {}, 10ms);
  const double distance = truth.object_in_head.norm();
  const auto& lens = world.lens_model();
  const double focal = parameters.focal_px.value_or(std::clamp(
      parameters.object_width_px * distance / parameters.object_width_m, lens.min_focal_px(), lens.max_focal_px()));
  robot.left_lens().command_focal_length(focal, 10ms);
  robot.right_lens().command_focal_length(focal, 10ms);
  hw::Frame frame;
  for (int i = 0; i < parameters.settle_frames; ++i) robot.left_camera().grab(frame, 10ms);
  const double size = std::clamp(std::round(parameters.template_footprint_m * focal / distance),
                                 double(parameters.min_region_px), double(parameters.max_region_px));
  return [&robot, size](const hw::StereoFrame& f) -> std::optional<cv::Rect2d> {
    auto& w = robot.world();
    const auto t = w.truth();
    auto k = f.left_lens.intrinsics;
    k.fx = k.fy = t.focal_px[0];
    const auto p = geometry::project(w.head_model().cameras(t.joints, k, k).left, t.object_in_head);
    if (!p.ok()) return std::nullopt;
    return cv::Rect2d(p.pixel.x() - 0.5 * (size - 1.0), p.pixel.y() - 0.5 * (size - 1.0), size, size);
  };
}

}  // namespace activesense::sim
