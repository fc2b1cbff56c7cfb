#pragma once
/// \file
/// The simulated scene (issue #8): a 10 m x 10 m room (floor, four walls and a ceiling with
/// procedural textures), a stand on the floor, and on it an object with an elliptical
/// cross-section and a printed label (by default a bottle whose label makes every rotation look
/// different, grippable from two directions 180 degrees apart; object_catalogue.hpp has others).
/// World frame: z up, origin on the floor at the room's centre. Its light is LightingParameters
/// (lighting.hpp).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "activesense/core/angles.hpp"
#include "activesense/geometry/intrinsics.hpp"
#include "activesense/sim/lighting.hpp"
#include "activesense/sim/robot_body.hpp"

namespace activesense::sim {

/// What is printed around the object's side (issue #19, item 8). `printed`: a textured ground
/// with a disc, lines of text and a bar code, every rotation different; `banded`: a dark ground
/// with a light band all round, a word, a disc and a zigzag on it; `plain`: little texture, a
/// matte ground (grey levels sd 6) with a faint ring on each side and a band all round, alike
/// after a half turn (its rotation shows mostly in its outline and shading).
enum class LabelDesign : std::uint8_t { printed, banded, plain };

/// The object and its stand. Defaults: a bottle 22 cm tall with a 6 cm x 9 cm elliptical
/// cross-section on a 55 cm stand, grippable at the object poses 90 and 270 degrees (the
/// paper's) within +-20 degrees, class 1. The object pose is its rotation relative to the line
/// of sight from the robot (task/ and classify/ use the same convention; see docs/sim.md); at
/// pose 0 its x axis points along the line of sight.
struct ObjectParameters {
  std::string name = "bottle";
  int object_class = 1;  ///< the class the classifier learns it as (section 2.2: the state is class and pose)
  double semi_axis_x_m = 0.030;  ///< half width along the object's x axis (the narrow side)
  double semi_axis_y_m = 0.045;  ///< half width along the object's y axis
  double height_m = 0.22;
  double stand_height_m = 0.55;  ///< the object's bottom above the floor
  double stand_radius_m = 0.06;
  std::vector<double> grip_poses_rad = {core::deg_to_rad(90.0), core::deg_to_rad(270.0)};
  double grip_acceptance_rad = core::deg_to_rad(20.0);
  /// The object looks alike after every turn of 2 pi / symmetry (its outline and its label): its
  /// pose can be told only up to such a turn.
  int symmetry = 1;
  LabelDesign label = LabelDesign::printed;
  std::uint64_t texture_seed = 7;  ///< the room's textures, and the label's drawn after them

  void validate() const;
  /// The object's centre (on its axis, at half height) above the floor.
  double centre_height_m() const { return stand_height_m + 0.5 * height_m; }
};

/// A camera placed in the world, with its lens' radial distortion: the viewing ray through the
/// normalised image point x = ((u - cx) / fx, (v - cy) / fy) is (x (1 + k1 |x|^2), 1) in the
/// optical frame (k1 = 0: a pinhole; k1 > 0: barrel distortion).
struct WorldCamera {
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  ///< optical frame: z forward
  geometry::PinholeIntrinsics<double> intrinsics;
  double distortion_k1 = 0.0;

  /// Where the point p of the optical frame (p.z() > 0) appears in the image.
  Eigen::Vector2d pixel(const Eigen::Vector3d& p) const;
};

/// What a ray hits.
enum class Surface : std::uint8_t { room, stand, object_side, object_top, robot };

/// A ray's first hit.
struct Hit {
  Surface surface = Surface::room;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< world frame
  double distance = 0.0;                             ///< along the unit ray
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< the surface's outward unit normal (world)
};

/// The scene and its ray-casting renderer. Rendering writes grey 8-bit images; the object and
/// stand are ray cast inside their projected bounding box, the room everywhere else, the
/// shadows on the floor inside the image box of the floor they may fall on. Textures are
/// generated once from the seed. Immutable after construction except for the object's pose;
/// render() is const and safe to call from several threads on distinct output images; it
/// renders bands of rows on OpenCV's threads (cv::setNumThreads), the image the same for any
/// number of them.
class Scene {
 public:
  explicit Scene(const ObjectParameters& object, const LightingParameters& lighting = {});

  const ObjectParameters& object() const { return object_; }
  const LightingParameters& lighting() const { return lighting_; }

  /// The object's pose on the floor: its axis at (x, y), rotated by yaw about z; (x, y) must be
  /// placeable().
  void set_object_pose(double x_m, double y_m, double yaw_rad);
  /// Whether the object may stand at `xy`: inside the room, 0.5 m from the walls.
  static bool placeable(const Eigen::Vector2d& xy);
  Eigen::Vector2d object_xy() const { return object_xy_; }
  double object_yaw_rad() const { return object_yaw_; }
  /// The object's centre in the world frame.
  Eigen::Vector3d object_centre() const;
  /// While held by the gripper the object moves with it; `lifted_m` raises it above the stand.
  void set_object_height_offset(double lifted_m) { lift_m_ = lifted_m; }
  /// The object no longer stands on the stand (placed elsewhere): the stand is drawn empty.
  void set_stand_xy(const Eigen::Vector2d& xy) { stand_xy_ = xy; }
  Eigen::Vector2d stand_xy() const { return stand_xy_; }
  double object_height_offset() const { return lift_m_; }

  /// Renders the scene's shading (before noise) into `out` (CV_8U, camera size), the
  /// radiance seen times `gain` (the light's change and the camera's exposure), with the
  /// robot's `bodies` (world frame; lit by the room, casting no shadows) in front of it.
  void render(const WorldCamera& camera, double gain, cv::Mat& out, const std::vector<BodyBox>& bodies = {}) const;

  /// The first surface along the ray through pixel (u, v) of `camera`, the robot's `bodies`
  /// (Surface::robot) among them.
  Hit trace(const WorldCamera& camera, double u, double v, const std::vector<BodyBox>& bodies = {}) const;

  /// The irradiance (relative to the nominal light) at `point` on a surface with unit `normal`
  /// seen from `camera`: the ambient light and every source's cosine term, less the sources the
  /// object or stand hide from it (with shadows on).
  double irradiance(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, const Eigen::Vector3d& camera) const;

 private:
  // A ray's hit on the object or stand before shading: t along the (unnormalised) ray, the
  // outward normal, and on the label its texture coordinates.
  struct SolidHit {
    double t = 0.0;
    Surface surface = Surface::room;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    double column = 0.0, row = 0.0;
  };
  bool hit_object(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, SolidHit& hit) const;
  bool hit_stand(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, SolidHit& hit) const;
  bool hit_solid(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, SolidHit& hit) const;
  // Whether the object (and the stand, if `stand`) hides the light at `distance_m` along the
  // unit `direction` from `point`.
  bool shadowed(const Eigen::Vector3d& point, const Eigen::Vector3d& direction, double distance_m, bool stand) const;
  // The irradiance at `point` on a surface with unit `normal` seen from `camera`, the sources
  // hidden by `occluders` left out.
  enum class Occluders { none, object, object_and_stand };
  double light(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, const Eigen::Vector3d& camera,
               Occluders occluders) const;
  // The grey level (gain 1) of the stand's hit at `point` seen from `camera`.
  float shade_stand(const SolidHit& hit, const Eigen::Vector3d& point, const Eigen::Vector3d& camera) const;
  // The object along one image row, columns [begin, end): hit_object and the object's shading in
  // arrays, so that the compiler vectorises them. Per column the hit's t (infinite where the ray
  // misses), its surface (0: none, 1: side, 2: top) and grey level (gain 1); the room's sources
  // light it as at its centre (`at_object`, one per source: the object is 22 cm tall and a lamp
  // 2 m away or more, with the defaults within 3 degrees and 7 % over it), a camera light
  // exactly; a Blinn-Phong highlight seen along the unit ray.
  struct ObjectRow {
    explicit ObjectRow(std::size_t columns)
        : dx(columns), dy(columns), dz(columns), vx(columns), vy(columns), vz(columns), t(columns),
          surface(columns), nx(columns), ny(columns), column(columns), row(columns), irradiance(columns),
          highlight(columns), half_cosine(columns), grey(columns) {}
    std::vector<double> dx, dy, dz, vx, vy, vz, t, surface, nx, ny, column, row, irradiance, highlight, half_cosine;
    std::vector<float> grey;
  };
  // The floor's shadows: where on the floor they may fall, per source, and that rectangle's box
  // in the image.
  struct FloorShadow {
    std::size_t source;
    Eigen::Vector2d low, high;
    bool holds(const Eigen::Vector2d& xy) const {
      return xy.x() >= low.x() && xy.x() <= high.x() && xy.y() >= low.y() && xy.y() <= high.y();
    }
  };
  std::vector<FloorShadow> floor_shadows() const;
  static cv::Rect floor_box(const WorldCamera& camera, const Eigen::Vector2d& low, const Eigen::Vector2d& high);
  float room_texel(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double& distance,
                   Eigen::Vector3d& point) const;
  // The image boxes of the object and of the stand (27 points of each's bounding box).
  struct SolidBoxes {
    cv::Rect object, stand;
  };
  SolidBoxes solid_boxes(const WorldCamera& camera) const;
  // Whether no source's light can reach the stand's side through the object: the object lies
  // above the stand's top and within its radius of the stand's axis. A side point's lit rays
  // then leave the stand's radius at once (they go outward), so they never meet the object.
  bool stand_side_unshadowed() const;
  // The image box of each body (the whole image for one reaching behind the camera).
  static std::vector<cv::Rect> body_boxes(const WorldCamera& camera, const std::vector<BodyBox>& bodies);
  // One image row of the room, rays d0 + u du for u in [begin, end); `lit` holds six tables of
  // 256 (floor, ceiling, the walls at x = +5, -5, y = +5, -5 m) from a texel to its lit grey level.
  // The ray through pixel (u, v) is r (x, y, 1 / (1 + k1 (x^2 + y^2))) with x = (u - cx) / fx,
  // y = (v - cy) / fy: `row_ray` holds r's columns, the row's y and the camera.
  struct RowRays {
    Eigen::Vector3d c0, c1, c2;
    double y, cx, inv_fx, k1;
    Eigen::Vector3d at(double u) const {
      const double x = (u - cx) * inv_fx;
      return x * c0 + y * c1 + c2 / (1.0 + k1 * (x * x + y * y));
    }
  };
  // `scratch` holds 2 (end - begin) ints.
  void render_room_row(const Eigen::Vector3d& origin, const RowRays& rays, const std::uint8_t* lit, std::uint8_t* row,
                       int begin, int end, std::int32_t* scratch) const;
  void render_object_row(const Eigen::Vector3d& origin, const RowRays& rays, int begin, int end,
                         const LightSource::Incidence* at_object, ObjectRow& out) const;

  ObjectParameters object_;
  LightingParameters lighting_;
  double highlight_cutoff_ = 1.0;       // cosines n.h below this add less than half a grey level
  std::vector<double> highlight_table_;  // (n.h)^shininess over [highlight_cutoff_, 1]; empty: no highlight
  Eigen::Vector2d object_xy_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d stand_xy_ = Eigen::Vector2d::Zero();
  double object_yaw_ = 0.0, cos_yaw_ = 1.0, sin_yaw_ = 0.0;
  double lift_m_ = 0.0;
  std::vector<std::uint8_t> room_texels_;  // the floor's, ceiling's and walls' (power-of-two sizes)
  cv::Mat label_;                          // CV_8U
};

}  // namespace activesense::sim
