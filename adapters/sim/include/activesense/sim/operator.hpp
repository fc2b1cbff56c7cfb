#pragma once
/// \file
/// The person who selects the target in the simulation. The paper does not say how its target
/// was selected; here the operator's part is played by a function that looks at the simulator's
/// ground truth: it points the head at the object, zooms in, lets the devices settle, then marks
/// the object's centre in the left image with a square the size the task's templates take at
/// that focal length and distance. The task itself never sees the ground truth.

#include <functional>
#include <optional>

#include <opencv2/core.hpp>

#include "activesense/hw/stereo_rig.hpp"
#include "activesense/sim/devices.hpp"

namespace activesense::sim {

/// How the operator selects. Plain value type with documented defaults.
struct OperatorParameters {
  /// The focal length both lenses go to before selecting; none: zoom in so that the object is
  /// about `object_width_px` wide (within the lens's range).
  std::optional<double> focal_px;
  double object_width_px = 40.0;
  double object_width_m = 0.09;       ///< the object's width for that zoom
  double template_footprint_m = 0.07; ///< the square covers this much of the object ...
  int min_region_px = 16;             ///< ... clamped to [min_region_px, max_region_px]
  int max_region_px = 48;
  int settle_frames = 75;             ///< frames grabbed while the head and lenses move there

  void validate() const;
};

/// The operator's choice of target: its region in the left image of a frame (none when the
/// object does not project into it).
using RegionSelector = std::function<std::optional<cv::Rect2d>(const hw::StereoFrame&)>;

/// Points the robot's head and lenses as the operator would (this advances the world by
/// `settle_frames` frames) and returns the selection. The robot must outlive the selector.
RegionSelector operator_selection(SimRobot& robot, const OperatorParameters& parameters = {});

}  // namespace activesense::sim
