#pragma once
/// \file
/// The pose classifier's training views from the simulator's turntable (section 2.2: the object
/// turned in front of the camera at the classification distance and focal length).

#include <vector>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/sim/world.hpp"

namespace activesense::sim {

/// Where and how the turntable is photographed. Plain value type.
struct TurntableTraining {
  double distance_m = 1.0;     ///< camera to the object's axis, horizontally
  double focal_px = 1000.0;
  int step_deg = 10;           ///< one pose every step_deg degrees
  int region_px = 128;         ///< the square region around the image centre that is kept
  std::vector<double> table_yaws_deg{0.0, 120.0, 240.0};  ///< the turntable's places in the room (backgrounds)
  std::vector<double> gains{0.9, 1.1};                    ///< lighting gains per view

  void validate() const;
};

/// The views of `world_parameters`' object (class 1), seen by the left camera from the robot's
/// head height, each with its mask of object pixels.
std::vector<classify::TrainingView> turntable_views(const WorldParameters& world_parameters,
                                                    const TurntableTraining& training = {});

}  // namespace activesense::sim
