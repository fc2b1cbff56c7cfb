#pragma once
/// \file
/// The person who selects the target in the simulation (issue #19, item 5). The paper does not
/// say how its target was selected; here the operator works from the images alone, as a person
/// at the robot's screen would: sees where the object appears in the left image (and how wide),
/// turns the head by that image offset until the object is near the centre (converting pixels to
/// angles with the robot's nominal calibration), zooms by the ratio of the width wanted to the
/// width seen, then clicks a square on the object, off by a click error in position and size.
/// Where the object appears is taken from the true cameras (what the image shows); the
/// operator never uses the object's distance or the true focal length. The task itself never
/// sees the ground truth. The same rule serves every arm of an experiment; an arm that fixes the
/// zoom sets `focal_px`.

#include <cstdint>
#include <functional>
#include <optional>

#include <opencv2/core.hpp>

#include "activesense/hw/stereo_rig.hpp"
#include "activesense/sim/devices.hpp"

namespace activesense::sim {

/// How the operator selects. Plain value type with documented defaults.
struct OperatorParameters {
  /// The focal length both lenses go to before selecting; none: zoom by the ratio of
  /// `object_width_px` to the width the object shows (within the lens's range).
  std::optional<double> focal_px;
  double object_width_px = 40.0;
  double object_width_m = 0.09;        ///< the object's width, as the operator knows it ...
  double template_footprint_m = 0.04;  ///< ... and the square covers this much of it (the task's templates)
  int min_region_px = 16;  ///< ... clamped to [min_region_px, max_region_px]
  int max_region_px = 48;
  int centring_steps = 3;     ///< look-and-turn steps that bring the object near the image centre
  int settle_frames = 25;       ///< frames grabbed after each head command ...
  int zoom_settle_frames = 75;  ///< ... and after the zoom command
  /// The click's error: the square's centre off by N(0, sd) pixels in x and y, its size by a
  /// factor 1 + N(0, sd); the width the operator reads for the zoom is off by the same factor.
  /// Drawn once per selection from the world's seed. 0 and 0: the ideal operator.
  double click_position_sd_px = 2.0;
  double click_size_sd = 0.10;

  void validate() const;
};

/// The operator's choice of target: its region in the left image of a frame (none when the
/// object does not project into it).
using RegionSelector = std::function<std::optional<cv::Rect2d>(const hw::StereoFrame&)>;

/// Points the robot's head and lenses as the operator would (this advances the world by
/// centring_steps x settle_frames + zoom_settle_frames frames) and returns the selection. The robot must
/// outlive the selector.
RegionSelector operator_selection(SimRobot& robot, const OperatorParameters& parameters = {});

}  // namespace activesense::sim
