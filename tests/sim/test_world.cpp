// The simulated world: rendering agrees with projection, scale follows the focal length,
// determinism, the gripper's acceptance, the turntable, the robot's mechanics.
#include <catch2/catch.hpp>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/geometry/projection.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/object_catalogue.hpp"
#include "activesense/task/base_controllers.hpp"

namespace as = activesense;
using as::geometry::Side;

namespace {

as::sim::WorldParameters quiet_world() {
  as::sim::WorldParameters p;
  p.render.noise_sd = 0.0;
  p.render.blur_sigma_px = 0.0;
  p.render.lighting_amplitude = 0.0;
  p.head_error = as::sim::HeadCalibrationError::ideal();
  p.lens_error = as::sim::LensCalibrationError::ideal();
  p.robot.encoder_noise_rad = 0.0;
  return p;
}

// Lets the world run until the head and lenses have reached their goals.
void settle(as::sim::World& world, int frames = 60) {
  for (int i = 0; i < frames; ++i) world.step();
}

// The stereo cameras as the sim renders them (true state), in the head frame.
as::geometry::StereoCameras<double> true_cameras(const as::sim::World& world) {
  const auto t = world.truth();
  return {t.cameras[0], t.cameras[1]};
}

}  // namespace

namespace {

// Moves the world's base by `displacement` with velocity commands closed on its odometry
// (task::RelativeMove, as the task backs off); returns the frames it took (500: not there).
int drive_by_odometry(as::sim::World& world, const as::hw::Pose2& displacement) {
  const as::task::RelativeMove move({}, world.odometry().pose, displacement);
  for (int frames = 0; frames < 500; ++frames) {
    const auto command = move.step(world.odometry().pose);
    if (command.done) {
      world.stop_base();
      return frames;
    }
    world.command_base_velocity(command.velocity);
    world.step();
  }
  return 500;
}

}  // namespace

TEST_CASE("sim: a surface point projects where the renderer draws it") {
  as::sim::World world(quiet_world());
  const auto t0 = world.truth();
  world.command_head(world.head_model().fixate(t0.object_in_head).joints, {});
  world.command_lens(Side::left, 400.0);
  world.command_lens(Side::right, 300.0);
  settle(world);
  const auto t = world.truth();
  const auto cameras = true_cameras(world);
  // A point on the object's label facing the robot: its pixel's ray hits that very point.
  const auto& object = world.parameters().object;
  for (const double height : {-0.08, 0.0, 0.07}) {
    const Eigen::Vector3d surface_world = t.object_world + Eigen::Vector3d(-object.semi_axis_x_m, 0.0, height);
    const Eigen::Vector3d in_head = t.object_in_head + Eigen::Vector3d(-object.semi_axis_x_m, 0.0, height);
    for (const Side side : {Side::left, Side::right}) {
      const auto projection = as::geometry::project(cameras[side], in_head);
      REQUIRE(projection.ok());
      // The world camera of this side, rebuilt from the public truth.
      as::sim::WorldCamera camera;
      Eigen::Isometry3d world_from_head = Eigen::Isometry3d::Identity();
      world_from_head.translation() =
          Eigen::Vector3d(t.robot.x_m, t.robot.y_m, 0.0) +
          Eigen::AngleAxisd(t.robot.yaw_rad, Eigen::Vector3d::UnitZ()) * world.parameters().robot.head_in_base_m;
      world_from_head.linear() = Eigen::AngleAxisd(t.robot.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      camera.world_from_camera = world_from_head * cameras[side].head_from_camera;
      camera.intrinsics = cameras[side].intrinsics;
      const auto hit = world.scene().trace(camera, projection.pixel.x(), projection.pixel.y());
      CHECK(hit.surface == as::sim::Surface::object_side);
      CHECK((hit.point - surface_world).norm() < 1e-9);
      // The world's own answer, in the head frame.
      const auto seen = world.seen_at(side, projection.pixel);
      CHECK(seen.surface == as::sim::Surface::object_side);
      CHECK((seen.point - in_head).norm() < 1e-9);
      CHECK(seen.normal.dot(-Eigen::Vector3d::UnitX()) == Approx(1.0).margin(1e-9));  // the label faces the robot
    }
  }
  CHECK_THROWS_AS(world.seen_at(Side::left, Eigen::Vector2d(std::nan(""), 0.0)), as::core::InvalidArgument);
}

TEST_CASE("sim: the object's silhouette is centred on the projected axis and scales with the focal length") {
  as::sim::World world(quiet_world());
  world.command_head(world.head_model().fixate(world.truth().object_in_head).joints, {});
  settle(world);
  const auto width_at = [&](double position) {
    world.command_lens(Side::left, position);
    settle(world, 80);
    const cv::Mat image = world.image(Side::left);
    // The object is lighter than the dark stand and the room behind it is textured: find the
    // object's columns on the row of the projected centre from the scene's ray casting.
    const auto cameras = true_cameras(world);
    const auto p = as::geometry::project(cameras.left, world.truth().object_in_head);
    as::sim::WorldCamera camera;
    const auto t = world.truth();
    Eigen::Isometry3d world_from_head = Eigen::Isometry3d::Identity();
    world_from_head.translation() =
        Eigen::Vector3d(t.robot.x_m, t.robot.y_m, 0.0) + world.parameters().robot.head_in_base_m;
    camera.world_from_camera = world_from_head * cameras.left.head_from_camera;
    camera.intrinsics = cameras.left.intrinsics;
    int first = -1, last = -1;
    for (int u = 0; u < image.cols; ++u) {
      if (world.scene().trace(camera, u, p.pixel.y()).surface == as::sim::Surface::object_side) {
        if (first < 0) first = u;
        last = u;
      }
    }
    REQUIRE(first >= 0);
    // Centred on the projection of the axis within a pixel.
    CHECK(std::abs(0.5 * (first + last) - p.pixel.x()) < 1.0);
    return double(last - first + 1);
  };
  const double wide = width_at(0.0), zoomed = width_at(500.0);
  const double ratio = world.lens_model(Side::left).intrinsics(500.0).fx / world.lens_model(Side::left).intrinsics(0.0).fx;
  CHECK(zoomed / wide == Approx(ratio).epsilon(0.05));
}

TEST_CASE("sim: the same seed gives the same images and truth, another seed other noise") {
  const auto run = [](std::uint64_t seed) {
    as::sim::WorldParameters p;
    p.seed = seed;
    as::sim::World world(p);
    world.command_base_velocity({0.1, 0.0, 0.05});
    for (int i = 0; i < 10; ++i) world.step();
    return std::pair{world.image(Side::left).clone(), world.truth().robot};
  };
  const auto [a, pa] = run(3);
  const auto [b, pb] = run(3);
  const auto [c, pc] = run(4);
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0.0);
  CHECK(pa.x_m == pb.x_m);
  CHECK(pa.yaw_rad == pb.yaw_rad);
  CHECK(cv::norm(a, c, cv::NORM_INF) > 0.0);
  CHECK(pa.x_m != pc.x_m);
}

TEST_CASE("sim: the rendered image holds the object where the camera looks, with the set noise") {
  as::sim::WorldParameters p;
  p.render.blur_sigma_px = 0.0;
  p.render.lighting_amplitude = 0.0;
  as::sim::World world(p);
  const cv::Mat first = world.image(Side::left).clone();
  REQUIRE(first.type() == CV_8U);
  REQUIRE(first.size() == cv::Size(640, 480));
  // Same frame, same image; the next frame differs by the pixel noise alone (nothing moves).
  CHECK(cv::norm(world.image(Side::left), first, cv::NORM_INF) == 0.0);
  world.step();
  cv::Mat difference;
  cv::subtract(world.image(Side::left), first, difference, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(difference, mean, sd);
  // The difference of two independent noise draws has sd sqrt(2) * 2 = 2.83 (less where clipped).
  CHECK(sd[0] == Approx(std::sqrt(2.0) * p.render.noise_sd).epsilon(0.05));
  CHECK(std::abs(mean[0]) < 0.05);
}

TEST_CASE("sim: the gripper holds the object only from the grippable directions") {
  const auto grip_from = [](double gripper_pose_deg, double intrusion_m,
                            const as::sim::ObjectParameters& object = as::sim::bottle()) {
    as::sim::WorldParameters p = quiet_world();
    p.object = object;
    p.robot.slip_sd = 0.0;
    p.robot.motion_noise_sd = 0.0;
    // The base faces the object with the object's axis `intrusion_m` inside the gripper's mouth.
    const double x = -(p.robot.gripper_mouth_x_m - intrusion_m);
    p.robot_start = {x, 0.0, 0.0};
    p.object_pose = {0.0, 0.0, as::core::deg_to_rad(gripper_pose_deg)};
    as::sim::World world(p);
    world.command_gripper(as::sim::World::GripperAction::close);
    for (int i = 0; i < 30; ++i) world.step();
    const auto state = world.gripper_state();
    CHECK(state.closed);
    CHECK_FALSE(state.busy);
    if (state.holding) CHECK(state.grip_position_m == Approx(intrusion_m).margin(1e-9));
    return state.holding;
  };
  CHECK(grip_from(90.0, 0.08));
  CHECK(grip_from(270.0, 0.08));
  CHECK(grip_from(90.0 + 19.0, 0.08));
  CHECK(grip_from(270.0 - 19.0, 0.08));
  CHECK_FALSE(grip_from(90.0 + 21.0, 0.08));
  CHECK_FALSE(grip_from(0.0, 0.08));
  CHECK_FALSE(grip_from(180.0, 0.08));
  CHECK_FALSE(grip_from(90.0, 0.01));  // not far enough inside
  CHECK_FALSE(grip_from(90.0, 0.20));  // behind the palm: the base would have hit the object
  // Each object from its own directions: the can across its narrower y axis within +-30 degrees,
  // the flask across its narrow x axis within +-15.
  CHECK(grip_from(0.0, 0.08, as::sim::can()));
  CHECK(grip_from(180.0 + 29.0, 0.08, as::sim::can()));
  CHECK_FALSE(grip_from(31.0, 0.08, as::sim::can()));
  CHECK_FALSE(grip_from(90.0, 0.08, as::sim::can()));
  CHECK(grip_from(270.0 + 14.0, 0.08, as::sim::flask()));
  CHECK_FALSE(grip_from(90.0 + 16.0, 0.08, as::sim::flask()));
}

TEST_CASE("sim: lift, back off and lower put the held object on the floor") {
  as::sim::WorldParameters p = quiet_world();
  p.robot_start = {-(p.robot.gripper_mouth_x_m - 0.08), 0.0, 0.0};
  p.object_pose = {0.0, 0.0, as::core::deg_to_rad(90.0)};
  as::sim::World world(p);
  const auto wait = [&](int frames) {
    for (int i = 0; i < frames; ++i) world.step();
  };
  world.command_gripper(as::sim::World::GripperAction::close);
  wait(20);
  REQUIRE(world.gripper_state().holding);
  world.command_gripper(as::sim::World::GripperAction::lift);
  wait(30);
  CHECK(world.truth().object_world.z() == Approx(p.object.centre_height_m() + p.robot.lift_height_m));
  REQUIRE(drive_by_odometry(world, {-0.5, 0.0, 0.0}) < 150);
  CHECK_FALSE(world.odometry().moving);
  CHECK(world.truth().object_world.x() == Approx(-0.5).margin(0.05));
  world.command_gripper(as::sim::World::GripperAction::lower);
  wait(30);
  world.command_gripper(as::sim::World::GripperAction::open);
  wait(20);
  CHECK_FALSE(world.gripper_state().holding);
  CHECK(world.truth().object_world.z() == Approx(0.5 * p.object.height_m));
}

TEST_CASE("sim: the turntable covers 0..360 degrees and every view differs") {
  as::sim::WorldParameters p = quiet_world();
  as::sim::World world(p);
  std::vector<cv::Mat> views;
  for (int deg = 0; deg < 360; deg += 30) views.push_back(world.turntable(as::core::deg_to_rad(double(deg)), {}));
  for (std::size_t i = 0; i < views.size(); ++i) {
    for (std::size_t j = i + 1; j < views.size(); ++j) CHECK(cv::norm(views[i], views[j], cv::NORM_L1) > 0.0);
  }
  // 360 degrees is 0 degrees.
  CHECK(cv::norm(world.turntable(as::core::two_pi<double>, {}), views[0], cv::NORM_INF) <= 1.0);
  // The object is at the image centre: the central pixel's ray hits it.
  CHECK(views[0].at<std::uint8_t>(240, 320) > 0);
}

TEST_CASE("sim: the base follows velocity commands closed on its odometry, the truth slips") {
  as::sim::WorldParameters p;
  p.robot.slip_sd = 0.05;
  as::sim::World world(p);
  REQUIRE(drive_by_odometry(world, {1.0, 0.5, as::core::deg_to_rad(30.0)}) < 500);
  const auto odometry = world.odometry().pose;
  CHECK(odometry.x_m == Approx(1.0).margin(0.005));
  CHECK(odometry.y_m == Approx(0.5).margin(0.005));
  CHECK(odometry.yaw_rad == Approx(as::core::deg_to_rad(30.0)).margin(0.005));
  // The true displacement differs by the slip, within a few per cent.
  const auto truth = world.truth().robot;
  const double travelled = std::hypot(truth.x_m - p.robot_start.x_m, truth.y_m - p.robot_start.y_m);
  CHECK(travelled != Approx(std::hypot(1.0, 0.5)).margin(1e-4));
  CHECK(travelled == Approx(std::hypot(1.0, 0.5)).epsilon(0.2));
}

TEST_CASE("sim: head and lens commands act after their latency, at their speed") {
  as::sim::WorldParameters p = quiet_world();
  p.robot.processing_s = 0.0;  // the motors' own latency (the task's processing: test_timing.cpp)
  as::sim::World world(p);
  world.command_head({0.0, as::core::deg_to_rad(-20.0), as::core::deg_to_rad(20.0)}, {});
  world.command_lens(Side::left, 1000.0);
  world.step();  // 40 ms: the head's latency has passed only now
  CHECK(world.truth().joints.vergence_left_rad == 0.0);
  CHECK(world.lens_position(Side::left) == 0.0);
  world.step();
  CHECK(world.truth().joints.vergence_left_rad ==
        Approx(-p.robot.head_speed_rad_s * p.render.frame_period_s).margin(1e-12));
  for (int i = 0; i < 10; ++i) world.step();
  CHECK(world.lens_position(Side::left) == Approx(p.robot.lens_speed_per_s * 10 * p.render.frame_period_s));
  CHECK(world.lens_moving(Side::left));
}

TEST_CASE("sim: invalid parameters are rejected with the parameter's name") {
  as::sim::WorldParameters p;
  p.render.noise_sd = -1.0;
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("noise_sd"));
  p = {};
  p.object.height_m = 0.0;
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("height_m"));
  p = {};
  p.object_pose.x_m = 20.0;
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("object position"));
  p = {};
  p.robot.gripper_palm_x_m = 1.0;
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("gripper_mouth_x_m"));
}

TEST_CASE("sim: radial distortion bends the rays off the pinhole's, the renderer and pixel() agree") {
  as::sim::WorldParameters p = quiet_world();
  as::sim::World world(p);
  as::sim::WorldCamera camera = world.turntable_camera(0.0, {});
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse();
  camera.distortion_k1 = 0.05;
  // A corner pixel's ray hits a point that pixel() maps back to that pixel.
  for (const auto& px : {Eigen::Vector2d(3.0, 4.0), Eigen::Vector2d(630.0, 470.0), Eigen::Vector2d(319.5, 239.5)}) {
    const auto hit = world.scene().trace(camera, px.x(), px.y());
    CHECK((camera.pixel(camera_from_world * hit.point) - px).norm() < 1e-6);
  }
  // Barrel distortion: a point seen at the image's corner by the pinhole appears nearer the centre.
  const auto& k = camera.intrinsics;
  const Eigen::Vector3d corner_ray((0.0 - k.cx) / k.fx, (0.0 - k.cy) / k.fy, 1.0);
  const Eigen::Vector2d distorted = camera.pixel(corner_ray);
  CHECK(distorted.x() > 0.5);
  CHECK(distorted.y() > 0.5);
  // The image changes toward the corners, not at the centre.
  cv::Mat pinhole, barrel;
  as::sim::WorldCamera ideal = camera;
  ideal.distortion_k1 = 0.0;
  world.scene().render(ideal, 1.0, pinhole);
  world.scene().render(camera, 1.0, barrel);
  CHECK(cv::norm(pinhole(cv::Rect(310, 230, 20, 20)), barrel(cv::Rect(310, 230, 20, 20)), cv::NORM_INF) <= 2.0);
  CHECK(cv::norm(pinhole(cv::Rect(0, 0, 40, 40)), barrel(cv::Rect(0, 0, 40, 40)), cv::NORM_L1) > 1000.0);
}

TEST_CASE("sim: the renderer's bands of rows give the same image on one thread and on several") {
  as::sim::World world(as::sim::WorldParameters{});
  world.command_head(world.head_model().fixate(world.truth().object_in_head).joints, {});
  world.command_lens(Side::left, 700.0);
  settle(world);
  const as::sim::WorldCamera camera = world.turntable_camera(0.4, {});
  const int threads = cv::getNumThreads();
  cv::Mat one, several;
  cv::setNumThreads(1);
  world.scene().render(camera, 1.0, one, world.gripper_bodies());
  cv::setNumThreads(4);
  world.scene().render(camera, 1.0, several, world.gripper_bodies());
  cv::setNumThreads(threads);
  CHECK(cv::countNonZero(one != several) == 0);
}

TEST_CASE("sim: the renderer draws the object at exactly the pixels whose ray trace() finds on it") {
  // The renderer's object pass (a row's rays in arrays, vectorised) against trace() (one ray,
  // Scene::hit_object): the pixels that change when the object is taken away (the stand left, no
  // shadows, so nothing else changes) are the pixels trace() finds on the object, from above and
  // from the side, near and at full zoom, with the barrel distortion, under the headlight and
  // under the room's lamps and window.
  as::sim::World world(quiet_world());
  as::sim::LightingParameters room;
  room.shadows = false;
  for (const auto& lighting : {as::sim::LightingParameters::headlight(), room}) {
    for (const double yaw_deg : {0.0, 37.0, 90.0}) {
      for (const auto& view : {as::sim::TurntableView{}, as::sim::TurntableView{2.5, 5000.0, 1.2}}) {
        as::sim::Scene with(world.parameters().object, lighting);
        const Eigen::Vector2d xy = world.scene().object_xy();  // where turntable_camera looks
        with.set_object_pose(xy.x(), xy.y(), as::core::deg_to_rad(yaw_deg));
        as::sim::Scene without = with;
        without.set_object_pose(xy.x() + 3.0, xy.y() + 3.0, 0.0);
        without.set_stand_xy(xy);
        as::sim::WorldCamera camera = world.turntable_camera(0.0, view);
        camera.distortion_k1 = 0.03;
        cv::Mat a, b;
        with.render(camera, 1.0, a);
        without.render(camera, 1.0, b);
        int object = 0, object_unchanged = 0, changed_elsewhere = 0;
        for (int v = 0; v < a.rows; ++v) {
          for (int u = 0; u < a.cols; ++u) {
            const auto surface = with.trace(camera, u, v).surface;
            const bool on_object = surface == as::sim::Surface::object_side || surface == as::sim::Surface::object_top;
            const bool changed = a.at<std::uint8_t>(v, u) != b.at<std::uint8_t>(v, u);
            object += on_object;
            object_unchanged += on_object && !changed;
            changed_elsewhere += !on_object && changed;
          }
        }
        INFO("yaw " << yaw_deg << " focal " << view.focal_px << " object pixels " << object);
        CHECK(object > 2000);
        CHECK(changed_elsewhere == 0);
        // An object pixel may match the room behind it by chance (the same grey level).
        CHECK(object_unchanged < object / 50);
      }
    }
  }
}
