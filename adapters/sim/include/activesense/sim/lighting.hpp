#pragma once
/// \file
/// The simulated room's light (issue #19, item 3): a window and ceiling lamps fixed in the room,
/// Lambertian shading by them, shadows of the object and its stand, a specular highlight on the
/// object, and a light on the camera for the ideal (headlight) world. With room-fixed light an
/// object's appearance depends on where the robot stands and how the object is turned, as the
/// paper's robot saw it ("different angles and lightings", section 2.2). The camera's
/// auto-exposure is RenderParameters::auto_exposure (world.hpp). docs/sim.md gives the defaults'
/// reasons and what is not modelled.

#include <vector>

#include <Eigen/Core>

namespace activesense::sim {

/// One light. Its `intensity` is the irradiance it gives a surface facing it, relative to the
/// nominal light under which textures and albedos show their grey levels (gain 1): for a lamp at
/// `lamp_reference_distance_m`, falling with the distance squared; for a window (a directional
/// source) everywhere; for a camera light (no falloff, never shadowed: the ideal headlight) on a
/// surface facing the camera.
struct LightSource {
  /// A lamp: a point source in the room; a window: a directional source (daylight); a camera
  /// light: a point source on the viewing camera (the ideal headlight).
  enum class Kind { lamp, window, camera };
  Kind kind = Kind::lamp;
  /// A lamp's position in the world (metres); a window's direction toward the light (any
  /// length, normalised on use); unused for a camera light.
  Eigen::Vector3d where = Eigen::Vector3d(0.0, 0.0, 2.9);
  double intensity = 0.5;

  /// The distance at which a lamp's irradiance on a facing surface is its intensity: about a
  /// ceiling lamp's height above a table.
  static constexpr double lamp_reference_distance_m = 2.5;

  /// How the light reaches a point: the unit direction toward the light, the irradiance it brings
  /// to a surface facing it there, and the light's distance (infinite for a window).
  struct Incidence {
    Eigen::Vector3d direction;
    double irradiance;
    double distance_m;
  };
  /// The light at `point`; `camera` is the viewing camera's centre (where a camera light is).
  Incidence at(const Eigen::Vector3d& point, const Eigen::Vector3d& camera) const;
};

/// The room's light. Defaults: daylight through a window in the wall at y = +5 m (from 37 degrees
/// above the horizon), two ceiling lamps, a little ambient light (the walls' inter-reflection), a
/// satin label with a highlight; shadows on.
struct LightingParameters {
  double ambient = 0.30;  ///< irradiance from every direction, relative to the nominal light
  std::vector<LightSource> sources = {
      {LightSource::Kind::window, Eigen::Vector3d(0.0, 0.8, 0.6), 0.55},
      {LightSource::Kind::lamp, Eigen::Vector3d(-1.5, -1.0, 2.9), 0.45},
      {LightSource::Kind::lamp, Eigen::Vector3d(1.5, 1.5, 2.9), 0.45}};
  /// Blinn-Phong highlight on the object: the peak grey level a source of intensity 1 adds, as a
  /// fraction of white (255), and its exponent (larger: a smaller, sharper highlight).
  double specular = 0.30;
  double shininess = 40.0;
  /// The object and stand shadow the floor, the object shadows the stand (the object is convex
  /// and the room's sources are above it, so nothing shadows the object). Not drawn: a shadow
  /// that reaches a wall (the object within about 1 m of one); Scene::irradiance has it.
  bool shadows = true;

  /// The ideal world's light: a light on the camera, shading 0.45 + 0.55 cos(angle to the
  /// camera) on the object and stand, the room's textures as they are, no highlight, no shadow,
  /// so that a pose looks alike from everywhere.
  static LightingParameters headlight() {
    return {0.45, {{LightSource::Kind::camera, Eigen::Vector3d::Zero(), 0.55}}, 0.0, 40.0, false};
  }
  /// Throws InvalidArgument for negative or non-finite intensities, a lamp outside the room or
  /// below 1.5 m (Scene: less than 0.3 m above the object's top), a window whose light does not
  /// come from above, a shininess below 1.
  void validate() const;
};

}  // namespace activesense::sim
