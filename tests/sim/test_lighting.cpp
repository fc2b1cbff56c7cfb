// The room's light (issue #19, item 3): Lambertian shading by room-fixed sources, the floor's and
// the stand's shadows, the object's highlight, auto-exposure; and the headlight of the ideal
// world, under which a pose looks alike from everywhere.
#include <catch2/catch.hpp>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "activesense/sim/world.hpp"

namespace as = activesense;
using as::geometry::Side;
using as::sim::LightingParameters;
using as::sim::LightSource;

namespace {

as::sim::WorldParameters still_world(const LightingParameters& lighting) {
  as::sim::WorldParameters p;
  p.lighting = lighting;
  p.render.noise_sd = 0.0;
  p.render.blur_sigma_px = 0.0;
  p.render.lighting_amplitude = 0.0;
  p.render.auto_exposure = as::sim::AutoExposure::fixed();
  return p;
}

// The object's pixels of a turntable view of pose `pose_deg` with the turntable at `place`
// turned by `table_yaw_deg` (the camera sees the same side of the object in every case).
cv::Mat object_pixels(const LightingParameters& lighting, const Eigen::Vector2d& place, double table_yaw_deg,
                      double pose_deg, double camera_height_m = 0.8) {
  auto p = still_world(lighting);
  p.object_pose = {place.x(), place.y(), as::core::deg_to_rad(table_yaw_deg)};
  as::sim::World world(p);
  const as::sim::TurntableView view{1.0, 1000.0, camera_height_m};
  const double pose = as::core::deg_to_rad(pose_deg);
  const cv::Rect box(320 - 64, 240 - 64, 128, 128);
  const cv::Mat image = world.turntable(pose, view)(box).clone();
  cv::Mat masked = cv::Mat::zeros(image.size(), CV_8U);
  image.copyTo(masked, world.turntable_mask(pose, view, box));
  return masked;
}

// The mean absolute difference of two equally masked images over their object pixels.
double mean_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat difference;
  cv::absdiff(a, b, difference);
  return cv::sum(difference)[0] / std::max(1, cv::countNonZero(a));
}

// A camera 2 m above the floor at (x, y), looking straight down (image up = world +y).
as::sim::WorldCamera looking_down(double x, double y, double focal_px = 600.0) {
  as::sim::WorldCamera camera;
  camera.world_from_camera.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  camera.world_from_camera.translation() = Eigen::Vector3d(x, y, 2.0);
  camera.intrinsics = {focal_px, focal_px, 319.5, 239.5, 640, 480};
  return camera;
}

}  // namespace

TEST_CASE("lighting: the headlight shades 0.45 + 0.55 cos toward the camera and lights the room as it is") {
  const as::sim::Scene scene({}, LightingParameters::headlight());
  const Eigen::Vector3d point(0.5, 0.2, 0.7), camera(-1.0, 0.4, 0.8);
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(-0.6, 0.8, 0), Eigen::Vector3d(0, 1, 0),
                                  Eigen::Vector3d(1, 0, 0)}) {
    const double cosine = std::max(0.0, n.dot((camera - point).normalized()));
    CHECK(scene.irradiance(point, n, camera) == Approx(0.45 + 0.55 * cosine).epsilon(1e-12));
  }
  // The room's texels as they are: the floor seen from above as under an ambient light of 1
  // alone, which gives every surface its texture's grey levels.
  LightingParameters plain;
  plain.ambient = 1.0;
  plain.sources.clear();
  const as::sim::Scene textures({}, plain);
  const auto down = looking_down(3.0, 3.0);
  cv::Mat lit, as_is;
  scene.render(down, 1.0, lit);
  textures.render(down, 1.0, as_is);
  CHECK(cv::norm(lit, as_is, cv::NORM_INF) == 0.0);
}

TEST_CASE("lighting: a lamp lights a surface by its cosine over the distance squared, a window by its cosine") {
  LightingParameters lighting;
  lighting.ambient = 0.2;
  lighting.sources = {{LightSource::Kind::lamp, Eigen::Vector3d(1.0, 1.0, 2.5), 0.4}};
  const as::sim::Scene lamp_only({}, lighting);
  const Eigen::Vector3d point(3.0, 1.0, 0.0);  // on the floor, far from the object
  const Eigen::Vector3d to_lamp = Eigen::Vector3d(1.0, 1.0, 2.5) - point;
  const double expected = 0.2 + 0.4 * std::pow(2.5 / to_lamp.norm(), 2) * to_lamp.normalized().z();
  CHECK(lamp_only.irradiance(point, Eigen::Vector3d::UnitZ(), {}) == Approx(expected).epsilon(1e-12));
  // A surface turned away from the lamp has the ambient light alone.
  CHECK(lamp_only.irradiance(point, Eigen::Vector3d::UnitX(), {}) == Approx(0.2).epsilon(1e-12));

  lighting.sources = {{LightSource::Kind::window, Eigen::Vector3d(0.0, 3.0, 4.0), 0.5}};
  const as::sim::Scene window_only({}, lighting);
  CHECK(window_only.irradiance(point, Eigen::Vector3d::UnitZ(), {}) == Approx(0.2 + 0.5 * 0.8).epsilon(1e-12));
  CHECK(window_only.irradiance({-4.0, -4.0, 0.0}, Eigen::Vector3d::UnitY(), {}) ==
        Approx(0.2 + 0.5 * 0.6).epsilon(1e-12));
}

TEST_CASE("lighting: the object and stand shadow the floor away from the window, only there") {
  LightingParameters lighting;
  lighting.sources = {{LightSource::Kind::window, Eigen::Vector3d(0.0, 0.8, 0.6), 0.6}};
  LightingParameters unshadowed = lighting;
  unshadowed.shadows = false;
  const as::sim::Scene scene({}, lighting), bright({}, unshadowed);
  // The window's light comes from +y at tan = 0.75: the stand's top edge (0.55 m) falls on the
  // floor 0.73 m on the -y side, the object's top (0.77 m) 1.03 m.
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  CHECK(scene.irradiance({0.0, -0.5, 0.0}, up, {}) == Approx(lighting.ambient).epsilon(1e-12));
  CHECK(scene.irradiance({0.0, -0.95, 0.0}, up, {}) == Approx(lighting.ambient).epsilon(1e-12));  // the object's
  CHECK(scene.irradiance({0.0, -1.2, 0.0}, up, {}) == Approx(lighting.ambient + 0.6 * 0.6).epsilon(1e-12));
  CHECK(scene.irradiance({0.0, 0.5, 0.0}, up, {}) == Approx(lighting.ambient + 0.6 * 0.6).epsilon(1e-12));
  CHECK(scene.irradiance({0.3, -0.5, 0.0}, up, {}) == Approx(lighting.ambient + 0.6 * 0.6).epsilon(1e-12));

  // Rendered from above: the shadow darkens a strip on the -y side by the ratio of the light
  // it leaves, and no pixel elsewhere.
  const auto down = looking_down(0.0, -0.6);
  cv::Mat with, without;
  scene.render(down, 1.0, with);
  bright.render(down, 1.0, without);
  const double ratio = lighting.ambient / (lighting.ambient + 0.6 * 0.6);
  int darkened = 0, beyond_stand = 0, wrong = 0;
  for (int v = 0; v < with.rows; ++v) {
    for (int u = 0; u < with.cols; ++u) {
      const int a = with.at<std::uint8_t>(v, u), b = without.at<std::uint8_t>(v, u);
      if (a == b) continue;
      const auto hit = scene.trace(down, u, v);
      if (hit.surface == as::sim::Surface::room && std::abs(a - ratio * b) <= 1.0 && hit.point.y() < 0.0) {
        ++darkened;
        beyond_stand += hit.point.y() < -0.80;  // the stand's shadow ends at -0.79 m
      } else if (hit.surface == as::sim::Surface::room) {
        ++wrong;
      }
    }
  }
  // 300 px per metre on the floor 2 m below: the shadows cover about 0.12 m^2, 10000 px, less
  // what the stand and object hide (measured 9382); the object's alone (y from -0.8 to -1.07 m,
  // 6 to 9 cm wide) about 0.02 m^2, 1800 px.
  CHECK(darkened > 7000);
  CHECK(beyond_stand > 1000);
  CHECK(wrong == 0);
}

TEST_CASE("lighting: the object shadows the stand's top on the side away from the lamp") {
  // The stand's top (z = 0.55 m, radius 6 cm) shows a ring around the object's footprint
  // (semi-axes 3 cm along x, 4.5 cm along y).
  LightingParameters lighting;
  lighting.sources = {{LightSource::Kind::lamp, Eigen::Vector3d(0.0, 0.0, 2.9), 0.5}};
  const as::sim::Scene overhead({}, lighting);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const auto lamp_light = [](const Eigen::Vector3d& point) {
    const Eigen::Vector3d to_lamp = Eigen::Vector3d(0.0, 0.0, 2.9) - point;
    return 0.5 * std::pow(2.5 / to_lamp.norm(), 2) * to_lamp.normalized().z();
  };
  for (const Eigen::Vector3d& ring : {Eigen::Vector3d(0.045, 0.0, 0.55), Eigen::Vector3d(0.0, 0.05, 0.55)}) {
    CHECK(overhead.irradiance(ring, up, {}) == Approx(lighting.ambient + lamp_light(ring)).epsilon(1e-12));
  }
  // The lamp 0.6 m toward +y: the ray from the ring's -y side to it passes through the object.
  lighting.sources = {{LightSource::Kind::lamp, Eigen::Vector3d(0.0, 0.6, 2.9), 0.5}};
  const as::sim::Scene aside({}, lighting);
  CHECK(aside.irradiance({0.0, -0.05, 0.55}, up, {}) == Approx(lighting.ambient).epsilon(1e-12));
  CHECK(aside.irradiance({0.0, 0.055, 0.55}, up, {}) > lighting.ambient + 0.4);
}

TEST_CASE("lighting: the highlight brightens the object where it mirrors a source toward the camera") {
  LightingParameters glossy;
  glossy.sources = {{LightSource::Kind::window, Eigen::Vector3d(-1.0, 0.0, 0.11), 0.6}};
  LightingParameters matte = glossy;
  matte.specular = 0.0;
  // The turntable camera west of the object at the height of its centre, the window's light
  // from the west, 6 degrees up: the label facing the camera mirrors the window into it.
  const double centre_height = as::sim::ObjectParameters{}.centre_height_m();
  const cv::Mat shiny = object_pixels(glossy, {0.0, 0.0}, 0.0, 0.0, centre_height);
  const cv::Mat dull = object_pixels(matte, {0.0, 0.0}, 0.0, 0.0, centre_height);
  cv::Mat gain;
  cv::subtract(shiny, dull, gain, cv::noArray(), CV_32F);
  double high = 0.0;
  cv::minMaxLoc(gain, nullptr, &high);
  // The peak: 255 x specular x the window's intensity x (n.h)^40 with n.h near 1.
  CHECK(high > 0.7 * 255.0 * glossy.specular * 0.6);
  CHECK(high <= 255.0 * glossy.specular * 0.6 + 1.0);
}

TEST_CASE("lighting: under the room's light a pose looks different from another place, under the headlight alike") {
  const Eigen::Vector2d here(0.0, 0.0), there(2.0, -2.0);
  for (const double pose_deg : {0.0, 90.0, 200.0}) {
    CAPTURE(pose_deg);
    const auto headlight = LightingParameters::headlight();
    // The same side of the object seen from another bearing (table turned) or another place:
    // the headlight moves with the camera, so the object's pixels are the same but for sampling.
    const double headlight_turned = mean_difference(object_pixels(headlight, here, 0.0, pose_deg),
                                                    object_pixels(headlight, here, 120.0, pose_deg));
    const double headlight_moved = mean_difference(object_pixels(headlight, here, 0.0, pose_deg),
                                                   object_pixels(headlight, there, 0.0, pose_deg));
    CHECK(headlight_turned < 1.0);
    CHECK(headlight_moved < 1.0);
    const LightingParameters room;
    const double room_turned =
        mean_difference(object_pixels(room, here, 0.0, pose_deg), object_pixels(room, here, 120.0, pose_deg));
    const double room_moved =
        mean_difference(object_pixels(room, here, 0.0, pose_deg), object_pixels(room, there, 0.0, pose_deg));
    CHECK(room_turned > 8.0);
    CHECK(room_moved > 3.0);
  }
}

TEST_CASE("lighting: auto-exposure holds the image's mean at its target as the light changes") {
  auto p = still_world(LightingParameters{});
  p.render.lighting_amplitude = 0.5;
  p.render.lighting_period_s = 20.0;
  p.robot.width = 160, p.robot.height = 120, p.robot.wide_focal_px = 125.0;  // the view of 640 x 480, smaller
  const auto mean_over_cycle = [&p](bool automatic) {
    p.render.auto_exposure = automatic ? as::sim::AutoExposure{} : as::sim::AutoExposure::fixed();
    as::sim::World world(p);
    double low = 255.0, high = 0.0;
    for (int frame = 0; frame < 500; ++frame) {  // 20 s at 25 Hz, an image every other frame
      if (frame % 2 == 0) {
        const double mean = cv::mean(world.image(Side::left))[0];
        low = std::min(low, mean), high = std::max(high, mean);
      }
      world.step();
    }
    return std::pair{low, high};
  };
  const auto [fixed_low, fixed_high] = mean_over_cycle(false);
  const auto [auto_low, auto_high] = mean_over_cycle(true);
  // The light's gain 1 +- 0.5: a fixed exposure's mean follows it by a factor 3.
  CHECK(fixed_high / fixed_low > 2.5);
  // The exposure control (time constant 0.3 s) lags a light whose logarithm changes by up to
  // 2 pi 0.5 / 20 s / (1 - 0.5) = 0.31 per second at its dimmest, 0.16 at its mean, by about
  // 0.3 s: 5 to 9 %.
  const double target = as::sim::AutoExposure{}.target_grey;
  CHECK(auto_low > 0.9 * target);
  CHECK(auto_high < 1.1 * target);
}

TEST_CASE("lighting: auto-exposure's first image is settled, a fixed exposure keeps gain 1") {
  auto p = still_world(LightingParameters{});
  p.lighting.ambient *= 0.5;
  for (auto& source : p.lighting.sources) source.intensity *= 0.5;  // a room half as bright
  p.render.auto_exposure = {};
  as::sim::World world(p);
  const double first = cv::mean(world.image(Side::left))[0];
  CHECK(first == Approx(p.render.auto_exposure.target_grey).epsilon(0.05));
  // In the default room the robot's start view settles at about 1.26: here twice that.
  const double settled = world.truth().exposure_gain[0];
  CHECK(settled > 2.0);
  CHECK(settled < 3.2);
  // A fixed exposure in the same room: the gain stays 1 and the image is dark.
  p.render.auto_exposure = as::sim::AutoExposure::fixed();
  as::sim::World fixed(p);
  CHECK(cv::mean(fixed.image(Side::left))[0] < 0.7 * first);
  CHECK(fixed.truth().exposure_gain[0] == 1.0);
}

TEST_CASE("lighting: bad light parameters are refused with the parameter's name") {
  const auto refused = [](const LightingParameters& lighting, const char* name) {
    CAPTURE(name);
    CHECK_THROWS_WITH(as::sim::Scene({}, lighting), Catch::Contains(name));
  };
  LightingParameters l;
  l.ambient = -0.1;
  refused(l, "ambient");
  l = {};
  l.ambient = std::nan("");
  refused(l, "ambient");
  l = {};
  l.sources[0].intensity = std::numeric_limits<double>::infinity();
  refused(l, "intensity");
  l = {};
  l.sources[1].where = Eigen::Vector3d(0.0, 0.0, 0.5);  // a lamp below the object's top
  refused(l, "lamp height");
  l = {};
  l.sources[1].where = Eigen::Vector3d(7.0, 0.0, 2.5);
  refused(l, "lamp position");
  l = {};
  l.sources[0].where = Eigen::Vector3d(0.0, 1.0, -0.2);  // daylight from below
  refused(l, "window direction");
  l = {};
  l.shininess = 0.5;
  refused(l, "shininess");
  as::sim::ObjectParameters tall;
  tall.stand_height_m = 1.2;  // the object's top at 1.42 m: a lamp at 1.6 m is too close above it
  l = {};
  l.sources[1].where = Eigen::Vector3d(-1.5, -1.0, 1.6);
  CHECK_THROWS_WITH(as::sim::Scene(tall, l), Catch::Contains("lamp height"));
  as::sim::WorldParameters p;
  p.render.auto_exposure.max_gain = 0.5;
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("auto-exposure gains"));
  p = {};
  p.render.auto_exposure.time_constant_s = -1.0;
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("time_constant_s"));
}
