#pragma once
/// \file
/// The pose classifier's training views from the simulator's turntable (section 2.2: the object
/// turned in front of the camera at the classification distance and focal length).

#include <vector>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/sim/world.hpp"

namespace activesense::sim {

/// Where and how the turntable is photographed. Plain value type. The turntable stands elsewhere
/// in the room than the robot's object (issue #19, item 7): the room's lamps and window light it
/// from other directions and distances, and each of the table's yaws turns the room's light
/// about the object once more, so that every pose is learnt under several lightings.
struct TurntableTraining {
  double distance_m = 1.0;     ///< camera to the object's axis, horizontally
  double focal_px = 1000.0;
  int step_deg = 10;           ///< one pose every step_deg degrees
  int region_px = 128;         ///< the square region around the image centre that is kept
  std::vector<double> table_yaws_deg{0.0, 120.0, 240.0};  ///< the table's turns: backgrounds and light directions
  std::vector<double> gains{0.9, 1.1};                    ///< lighting gains per view
  Eigen::Vector2d place_m = Eigen::Vector2d(2.0, -2.0);   ///< the turntable's axis on the floor
  /// The lightings every view is taken under; empty: the world's (WorldParameters::lighting).
  std::vector<LightingParameters> lightings;
  /// The objects put on the turntable, each learnt as its ObjectParameters::object_class (their
  /// classes distinct); empty: the world's object (WorldParameters::object).
  std::vector<ObjectParameters> objects;

  void validate() const;
};

/// The views of the training's objects (or of `world_parameters`' object), each labelled with its
/// class, seen by the left camera from the robot's head height, each with its mask of object
/// pixels; object by object, then lighting, table turn, pose and gain.
std::vector<classify::TrainingView> turntable_views(const WorldParameters& world_parameters,
                                                    const TurntableTraining& training = {});

}  // namespace activesense::sim
