#pragma once
// Test support: the paper's head (baseline 0.3 m) with two 10x zoom lenses (fx 500 .. 5000 px on a
// 640x480 sensor, pixel noise 0.5 px), fixating a target.

#include <Eigen/Core>

#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/zoom/planner.hpp"

namespace activesense::test {

struct ZoomScene {
  double unit = 1.0;  // 1 for metres, 1000 for millimetres
  geometry::StereoHead<double> head{0.3 * unit};
  geometry::ZoomLensModeld lens = geometry::ZoomLensModeld::parametric({500, 500, 319.5, 239.5, 640, 480}, 10.0);

  explicit ZoomScene(double unit_ = 1.0) : unit(unit_), head(0.3 * unit_) {}

  zoom::ZoomPlanner<double> planner(zoom::ZoomPlannerParameters<double> p = {}) const {
    return zoom::ZoomPlanner<double>(head, lens, lens, p);
  }

  // A target at `position` (metres), looked at with the given offset of the gaze point, with an
  // isotropic position uncertainty of sd sigma_m, lenses now at `zoom_position`.
  zoom::ZoomPlanningInput<double> input(const Eigen::Vector3d& position, double sigma_m,
                                        const Eigen::Vector3d& gaze_offset = Eigen::Vector3d::Zero(),
                                        double zoom_position = 0.0) const {
    zoom::ZoomPlanningInput<double> in;
    in.position = position * unit;
    in.position_covariance = Eigen::Matrix3d::Identity() * (sigma_m * unit) * (sigma_m * unit);
    in.joints = head.fixate((position + gaze_offset) * unit).joints;
    in.left_position = in.right_position = zoom_position;
    return in;
  }
};

}  // namespace activesense::test
