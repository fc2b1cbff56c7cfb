#include "activesense/sim/lighting.hpp"

#include <cmath>
#include <limits>

#include "activesense/core/check.hpp"

namespace activesense::sim {

LightSource::Incidence LightSource::at(const Eigen::Vector3d& point, const Eigen::Vector3d& camera) const {
  switch (kind) {
    case Kind::window:
      return {where.normalized(), intensity, std::numeric_limits<double>::infinity()};
    case Kind::camera: {
      const Eigen::Vector3d to = camera - point;
      const double distance = to.norm();
      return {to / distance, intensity, distance};
    }
    case Kind::lamp:
    default: {
      const Eigen::Vector3d to = where - point;
      const double distance = to.norm();
      const double ratio = lamp_reference_distance_m / distance;
      return {to / distance, intensity * ratio * ratio, distance};
    }
  }
}

void LightingParameters::validate() const {
  core::require(std::isfinite(ambient) && ambient >= 0.0, "ambient", ambient, "must be finite and non-negative");
  core::require(std::isfinite(specular) && specular >= 0.0, "specular", specular, "must be finite and non-negative");
  core::require(std::isfinite(shininess) && shininess >= 1.0, "shininess", shininess, "must be at least 1");
  for (const auto& source : sources) {
    core::require(std::isfinite(source.intensity) && source.intensity >= 0.0, "light intensity", source.intensity,
                  "must be finite and non-negative");
    core::require(source.where.allFinite(), "light position", source.where.norm(), "must be finite");
    if (source.kind == LightSource::Kind::lamp) {
      // Inside the 10 m x 10 m x 3 m room, under the ceiling (Scene also wants it 0.3 m above the
      // object's top, so that nothing shadows the object).
      core::require(std::abs(source.where.x()) < 5.0 && std::abs(source.where.y()) < 5.0, "lamp position",
                    source.where.head<2>().norm(), "must be inside the room");
      core::require(source.where.z() >= 1.5 && source.where.z() < 3.0, "lamp height", source.where.z(),
                    "must be in [1.5, 3) m");
    } else if (source.kind == LightSource::Kind::window) {
      core::require(source.where.norm() > 0.0 && source.where.z() > 0.1 * source.where.norm(), "window direction",
                    source.where.z(), "must come from above the horizon, at least 5.7 degrees");
    }
  }
}

}  // namespace activesense::sim
