#include "activesense/sim/turntable_training.hpp"

#include <cmath>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"

namespace activesense::sim {

void TurntableTraining::validate() const {
  core::require_positive("distance_m", distance_m);
  core::require_positive("focal_px", focal_px);
  core::require(step_deg >= 1 && step_deg <= 360, "step_deg", step_deg, "must be in [1, 360]");
  core::require(region_px >= 8, "region_px", region_px, "must be at least 8");
  core::require(!table_yaws_deg.empty(), "table_yaws_deg", table_yaws_deg.size(), "must not be empty");
  for (const double yaw : table_yaws_deg) core::require(std::isfinite(yaw), "table_yaws_deg", yaw, "must be finite");
  core::require(!gains.empty(), "gains", gains.size(), "must not be empty");
  for (const double gain : gains) core::require_positive("gains", gain);
  core::require(place_m.allFinite(), "place_m", place_m.norm(), "must be finite");
  for (const auto& lighting : lightings) lighting.validate();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    objects[i].validate();
    for (std::size_t j = 0; j < i; ++j) {
      core::require(objects[j].object_class != objects[i].object_class, "objects", objects[i].object_class,
                    "must have distinct classes");
    }
  }
}

std::vector<classify::TrainingView> turntable_views(const WorldParameters& world_parameters,
                                                    const TurntableTraining& training) {
  training.validate();
  const TurntableView view{training.distance_m, training.focal_px, world_parameters.robot.head_in_base_m.z()};
  const int size = training.region_px;
  core::require(size <= world_parameters.robot.width && size <= world_parameters.robot.height, "region_px", size,
                "must fit into the image");
  const cv::Rect box((world_parameters.robot.width - size) / 2, (world_parameters.robot.height - size) / 2, size, size);
  const std::vector<LightingParameters> lightings =
      training.lightings.empty() ? std::vector<LightingParameters>{world_parameters.lighting} : training.lightings;
  const std::vector<ObjectParameters> objects =
      training.objects.empty() ? std::vector<ObjectParameters>{world_parameters.object} : training.objects;
  std::vector<classify::TrainingView> views;
  for (const auto& object : objects) {
    for (std::size_t l = 0; l < lightings.size(); ++l) {
      for (const double table_yaw_deg : training.table_yaws_deg) {
        WorldParameters p = world_parameters;
        p.object = object;
        p.lighting = lightings[l];
        p.object_pose = {training.place_m.x(), training.place_m.y(), core::deg_to_rad(table_yaw_deg)};
        const double yaw_deg = std::fmod(std::fmod(table_yaw_deg, 360.0) + 360.0, 360.0);  // [0, 360)
        p.seed = world_parameters.seed + 1000 + 1000 * std::uint64_t(l) + std::uint64_t(yaw_deg);
        World world(p);
        for (int deg = 0; deg < 360; deg += training.step_deg) {
          const double pose = core::deg_to_rad(double(deg));
          const cv::Mat mask = world.turntable_mask(pose, view, box);
          for (const double gain : training.gains) {
            views.push_back({world.turntable(pose, view, gain)(box).clone(), object.object_class, pose, mask});
          }
        }
      }
    }
  }
  return views;
}

}  // namespace activesense::sim
