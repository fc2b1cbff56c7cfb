// The stereo target tracker on the simulated robot: initialisation on the true regions, the
// loss count, re-centring on a point, the ego-motion's and the prediction's refusals.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "activesense/sim/devices.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/task/stereo_target_tracker.hpp"

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

// The object's projection in one camera, by the ground truth (the true cameras).
Eigen::Vector2d true_pixel(as::sim::SimRobot& robot, as::geometry::Side side, const Eigen::Vector3d& point) {
  const auto t = robot.world().truth();
  return as::geometry::project(t.cameras[side == as::geometry::Side::left ? 0 : 1], point).pixel;
}

// The world without calibration error: re-centring's depth is checked against the true geometry.
as::sim::WorldParameters calibrated_world() {
  as::sim::WorldParameters p;
  p.head_error = as::sim::HeadCalibrationError::ideal();
  p.lens_error = as::sim::LensCalibrationError::ideal();
  return p;
}

cv::Rect2d square_at(const Eigen::Vector2d& c, double s) { return {c.x() - 0.5 * (s - 1.0), c.y() - 0.5 * (s - 1.0), s, s}; }

// A tracker started on the object's true regions after the operator pointed the head at it.
struct Tracked {
  as::sim::SimRobot robot{calibrated_world()};
  as::task::StereoTargetTracker tracker;
  as::hw::StereoFrame frame;
  explicit Tracked(const as::task::StereoTrackerParameters& parameters = {}) : tracker(parameters) {
    as::sim::OperatorParameters o;
    o.focal_px = 1200.0;
    o.zoom_settle_frames = 60;
    as::sim::operator_selection(robot, o);
    REQUIRE(robot.rig().grab(frame, 100ms) == DeviceStatus::ok);
    const Eigen::Vector3d object = robot.world().truth().object_in_head;
    REQUIRE(tracker.initialise(frame, robot.head().geometry(),
                               square_at(true_pixel(robot, as::geometry::Side::left, object), 32),
                               square_at(true_pixel(robot, as::geometry::Side::right, object), 32)));
  }
};

}  // namespace

TEST_CASE("stereo target tracker: a target that vanished is lost after its frame count") {
  Tracked s;
  auto& tracker = s.tracker;
  auto& robot = s.robot;
  const auto& frame = s.frame;
  // Blank frames: nothing to track.
  as::hw::StereoFrame blank = frame;
  int lost_at = -1;
  for (int i = 1; i <= 20 && lost_at < 0; ++i) {
    blank.left = cv::Mat(480, 640, CV_8U, cv::Scalar(128));
    blank.right = cv::Mat(480, 640, CV_8U, cv::Scalar(128));
    blank.stamp = frame.stamp + std::chrono::milliseconds(40 * i);
    const auto o = tracker.update(blank, robot.head().geometry());
    CHECK(o.position.allFinite());
    if (o.status == as::task::TargetStatus::lost) lost_at = i;
  }
  CHECK(lost_at == tracker.parameters().lost_after_frames);
}

TEST_CASE("stereo target tracker: re-centring moves the tracked point to the one given, matched in depth") {
  Tracked s;
  const Eigen::Vector3d before = s.tracker.filter().state().head<3>();
  const Eigen::Vector3d object = s.robot.world().truth().object_in_head;
  // The estimate starts at the object's centre (the regions were centred on its projection);
  // asked: 1 cm up from there and 5 cm further along the line of sight. The right match finds
  // the patch where it is: on the object's visible surface, between its semi-axes (3 and
  // 4.5 cm) in front of the centre.
  const Eigen::Vector3d up = before + Eigen::Vector3d(0.0, 0.0, 0.01);
  const Eigen::Vector3d asked = up + 0.05 * up.normalized();
  REQUIRE(s.tracker.recentre(s.frame, s.robot.head().geometry(), asked));
  const Eigen::Vector3d after = s.tracker.filter().state().head<3>();
  INFO("after " << after.transpose() << " up " << up.transpose() << " asked " << asked.transpose());
  CHECK(object.norm() - after.norm() > 0.02);
  CHECK(object.norm() - after.norm() < 0.05);
  CHECK((after - object).norm() < 0.06);
  // The left template was taken at the point's projection.
  const auto cameras = s.frame.cameras(s.robot.head().geometry());
  CHECK((s.tracker.tracker(as::geometry::Side::left).position() - as::geometry::project(cameras.left, asked).pixel)
            .norm() < 1e-6);
}

TEST_CASE("stereo target tracker: the right image confirms a point on the object and refuses one beside it") {
  Tracked s;
  const auto& head = s.robot.head().geometry();
  const Eigen::Matrix<double, 9, 1> x = s.tracker.filter().state();
  const Eigen::Vector3d on = x.head<3>();
  const Eigen::Vector3d object = s.robot.world().truth().object_in_head;
  const auto confirmed = s.tracker.confirm(s.frame, head, on, 0.1);
  REQUIRE(confirmed);
  CHECK(s.tracker.filter().state() == x);  // confirming changes nothing
  // Triangulated on the object's visible surface (between its semi-axes, 3 and 4.5 cm, in front
  // of the centre), seen in the left image where the point projects.
  CHECK(object.norm() - confirmed->position.norm() > 0.02);
  CHECK(object.norm() - confirmed->position.norm() < 0.05);
  const auto cameras = s.frame.cameras(head);
  CHECK((confirmed->left_px - as::geometry::project(cameras.left, on).pixel).norm() < 1e-9);
  // 10 cm to either side at the same range (the object is 6 to 9 cm across): the patch there
  // shows the room behind the object, metres away, which the right image does not put at the
  // point's range.
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(on).normalized();
  CHECK_FALSE(s.tracker.confirm(s.frame, head, on + 0.10 * side, 0.1));
  CHECK_FALSE(s.tracker.confirm(s.frame, head, on - 0.10 * side, 0.1));
  // 3 cm behind the surface along the line of sight: the match puts it on the surface, within
  // 10 cm of the range asked but not within 1 cm. Bad input is refused.
  const Eigen::Vector3d behind = on + 0.03 * on.normalized();
  CHECK(s.tracker.confirm(s.frame, head, behind, 0.1));
  CHECK_FALSE(s.tracker.confirm(s.frame, head, behind, 0.01));
  CHECK_FALSE(s.tracker.confirm(s.frame, head, on, std::nan("")));
  CHECK_FALSE(s.tracker.confirm(s.frame, head, Eigen::Vector3d(std::nan(""), 0.0, 1.0), 0.1));
  CHECK_FALSE(s.tracker.confirm(s.frame, head, Eigen::Vector3d(-1.0, 0.0, 0.0), 0.1));
  // Re-centring on the confirmed point: the templates where it is seen, the filter's position
  // its triangulation, the velocity kept.
  REQUIRE(s.tracker.recentre(s.frame, *confirmed));
  CHECK((s.tracker.filter().state().head<3>() - confirmed->position).norm() < 1e-12);
  CHECK(s.tracker.filter().state().segment<3>(3) == x.segment<3>(3));
  CHECK((s.tracker.tracker(as::geometry::Side::left).position() - confirmed->left_px).norm() < 1e-6);
  CHECK((s.tracker.tracker(as::geometry::Side::right).position() - confirmed->right_px).norm() < 1e-6);
}

namespace {

// The frame with its right image moved down by `rows` (the top row repeated), its stamp `dt_ms`
// later: what a vertical calibration error between the cameras looks like.
as::hw::StereoFrame right_moved_down(const as::hw::StereoFrame& frame, int rows, int dt_ms) {
  as::hw::StereoFrame moved = frame;
  moved.right = cv::Mat();  // a buffer of its own: the copy shares the frame's
  cv::copyMakeBorder(frame.right.rowRange(0, frame.right.rows - rows), moved.right, rows, 0, 0, 0, cv::BORDER_REPLICATE);
  moved.stamp = frame.stamp + std::chrono::milliseconds(dt_ms);
  return moved;
}

}  // namespace

TEST_CASE("stereo target tracker: a right match off the tracked pair's rows is refused and the pair's own rows are followed") {
  as::task::StereoTrackerParameters checked;
  checked.match_max_row_offset_px = 3.0;  // the check is off by default
  Tracked s(checked);
  const auto& head = s.robot.head().geometry();
  const Eigen::Vector3d on = s.tracker.filter().state().head<3>();
  // The calibrated world: the true matches lie on the nominal rows.
  CHECK(std::abs(s.tracker.row_offset_px(s.frame.right_lens.intrinsics.fy)) < 1.0);
  REQUIRE(s.tracker.confirm(s.frame, head, on, 0.1));
  // The right image 5 rows lower (the match window reaches 6 rows up and down): the patch is
  // found there, 5 rows off the pair's, and refused; without the check it is confirmed.
  const auto moved = right_moved_down(s.frame, 5, 40);
  CHECK_FALSE(s.tracker.confirm(moved, head, on, 0.1));
  as::task::StereoTrackerParameters unchecked;
  unchecked.match_max_row_offset_px = std::numeric_limits<double>::infinity();
  as::task::StereoTargetTracker without(unchecked);
  REQUIRE(without.initialise(s.frame, head, square_at(s.tracker.tracker(as::geometry::Side::left).position(), 32),
                             square_at(s.tracker.tracker(as::geometry::Side::right).position(), 32)));
  const auto found = without.confirm(moved, head, on, 0.1);
  REQUIRE(found);
  CHECK(found->right_px.y() - s.tracker.confirm(s.frame, head, on, 0.1)->right_px.y() == Approx(5.0).margin(0.5));
  // A pair tracked on such frames moves its row offset there (a fifth of the way a frame: 97 %
  // after 16 frames), and the match on its rows is confirmed again.
  for (int i = 1; i <= 16; ++i) {
    const auto o = s.tracker.update(right_moved_down(s.frame, 5, 40 * i), head);
    REQUIRE(o.status == as::task::TargetStatus::stereo);
  }
  const double fy = s.frame.right_lens.intrinsics.fy;
  INFO("row offset " << s.tracker.row_offset_px(fy));
  CHECK(s.tracker.row_offset_px(fy) > 4.0);
  CHECK(s.tracker.row_offset_px(fy) < 6.0);
  CHECK(s.tracker.row_offset_px(2.0 * fy) == Approx(2.0 * s.tracker.row_offset_px(fy)));  // an angle: it follows the zoom
  CHECK(s.tracker.confirm(right_moved_down(s.frame, 5, 680), head, on, 0.1));
  CHECK_FALSE(s.tracker.confirm(right_moved_down(s.frame, 0, 680), head, on, 0.1));
  // A re-centring that finds no match (here: none is perfect, the moved image is noisy) takes
  // the right template on the pair's rows, not at the nominal projection: the pair keeps its
  // offset instead of losing it.
  as::task::StereoTrackerParameters strict = checked;
  strict.recentre_min_zncc = 1.0;
  as::task::StereoTargetTracker picky(strict);
  // (Started on the moved images: its pair lies 5 rows off from the start.)
  REQUIRE(picky.initialise(right_moved_down(s.frame, 5, 0), head,
                           square_at(s.tracker.tracker(as::geometry::Side::left).position(), 32),
                           square_at(s.tracker.tracker(as::geometry::Side::right).position(), 32)));
  CHECK(picky.row_offset_px(fy) == Approx(s.tracker.row_offset_px(fy)).margin(1.0));
  auto noisy = right_moved_down(s.frame, 5, 700);
  cv::Mat noise(noisy.right.size(), CV_16S);
  cv::randn(noise, 0.0, 6.0);
  cv::Mat sum;
  noisy.right.convertTo(sum, CV_16S);
  sum += noise;
  sum.convertTo(noisy.right, CV_8U);
  const double before = picky.row_offset_px(fy);
  REQUIRE(picky.recentre(noisy, head, on));
  const auto cameras = noisy.cameras(head);
  const double projected = as::geometry::project(cameras.right, on).pixel.y();
  CHECK(picky.tracker(as::geometry::Side::right).position().y() - projected == Approx(before).margin(0.01));
  // The check's parameter: positive (infinity: off).
  as::task::StereoTrackerParameters bad;
  bad.match_max_row_offset_px = 0.0;
  CHECK_THROWS(as::task::StereoTargetTracker(bad));
  bad.match_max_row_offset_px = std::nan("");
  CHECK_THROWS(as::task::StereoTargetTracker(bad));
}

TEST_CASE("stereo target tracker: re-centring on a point that does not project, or NaN, changes nothing") {
  Tracked s;
  const Eigen::Matrix<double, 9, 1> x = s.tracker.filter().state();
  CHECK_FALSE(s.tracker.recentre(s.frame, s.robot.head().geometry(), Eigen::Vector3d(-1.0, 0.0, 0.0)));
  CHECK_FALSE(s.tracker.recentre(s.frame, s.robot.head().geometry(), Eigen::Vector3d(std::nan(""), 0.0, 1.0)));
  CHECK(s.tracker.filter().state() == x);
}

TEST_CASE("stereo target tracker: a non-finite ego-motion is refused and a past stamp predicts nothing") {
  Tracked s;
  const Eigen::Matrix<double, 9, 1> x = s.tracker.filter().state();
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  CHECK_FALSE(s.tracker.apply_ego_motion(bad));
  CHECK(s.tracker.filter().state() == x);
  CHECK(s.tracker.predicted(s.frame.stamp - std::chrono::milliseconds(40)).state() == x);
  // (At rest the state stays; the covariance grows.)
  CHECK(s.tracker.predicted(s.frame.stamp + std::chrono::milliseconds(40)).covariance().trace() >
        s.tracker.filter().covariance().trace());
  as::task::StereoTargetTracker idle;
  CHECK_FALSE(idle.apply_ego_motion(Eigen::Isometry3d::Identity()));
  CHECK(idle.update(s.frame, s.robot.head().geometry()).status == as::task::TargetStatus::not_initialised);
}

TEST_CASE("stereo target tracker: holding until a later stamp moves the filter's time without a prediction") {
  Tracked t;
  as::hw::StereoFrame next;
  REQUIRE(t.robot.rig().grab(next, 100ms) == DeviceStatus::ok);
  REQUIRE(t.tracker.update(next, t.robot.head().geometry()).status == as::task::TargetStatus::stereo);
  const Eigen::Matrix<double, 9, 1> before = t.tracker.filter().state();
  const Eigen::Matrix<double, 9, 9> covariance = t.tracker.filter().covariance();
  // The robot stood for 70 s: position and covariance kept, velocity and acceleration zero, and
  // a prediction to the stamp held changes nothing.
  const as::core::Stamp later = next.stamp + 70s;
  t.tracker.hold_until(later);
  CHECK(t.tracker.filter().state().head<3>() == before.head<3>());
  CHECK(t.tracker.filter().state().tail<6>().isZero());
  CHECK(t.tracker.filter().covariance() == covariance);
  CHECK(t.tracker.predicted(later).covariance() == covariance);
  // An earlier stamp changes nothing.
  t.tracker.hold_until(next.stamp);
  CHECK(t.tracker.filter().covariance() == covariance);
  CHECK(t.tracker.predicted(later).covariance() == covariance);
}

TEST_CASE("stereo target tracker: undistorted by the lens calibration, an off-centre target triangulates where it is") {
  // Only the lenses' distortion differs from the nominal robot (strong barrel at the wide end);
  // the calibration table carries it (sim::draw_lens). The object is brought 20 degrees off the
  // image centre, where the distortion moves it by pixels; both trackers start on its true
  // (distorted) image positions and track it over ten frames.
  as::sim::WorldParameters p = calibrated_world();
  p.lens_error.distortion_k1_wide = 0.12;
  as::sim::SimRobot robot{p};
  as::sim::OperatorParameters o;
  o.focal_px = 500.0;
  o.zoom_settle_frames = 60;
  as::sim::operator_selection(robot, o);
  as::hw::HeadState state;
  REQUIRE(robot.head().read_state(state, as::hw::ReadingTime::latest(), 100ms) == DeviceStatus::ok);
  auto goal = state.joints;
  goal.tilt_rad += 0.15;
  goal.vergence_left_rad += 0.35;
  goal.vergence_right_rad += 0.35;
  REQUIRE(robot.head().command(goal, {}, 100ms) == DeviceStatus::ok);
  as::hw::StereoFrame frame;
  for (int i = 0; i < 60; ++i) REQUIRE(robot.rig().grab(frame, 100ms) == DeviceStatus::ok);
  const auto truth = robot.world().truth();
  std::array<Eigen::Vector2d, 2> seen;
  for (int i = 0; i < 2; ++i) {
    const auto& camera = truth.cameras[std::size_t(i)];
    const as::sim::WorldCamera lens{Eigen::Isometry3d::Identity(), camera.intrinsics, truth.distortion_k1[std::size_t(i)]};
    seen[std::size_t(i)] = lens.pixel(camera.head_from_camera.inverse() * truth.object_in_head);
    REQUIRE(camera.intrinsics.contains(seen[std::size_t(i)].x(), seen[std::size_t(i)].y(), 40.0));
  }
  const double off_centre_px = (seen[0] - Eigen::Vector2d(truth.cameras[0].intrinsics.cx, truth.cameras[0].intrinsics.cy)).norm();
  REQUIRE(frame.left_lens.distortion.k1 < 0.0);  // barrel, as plumb_bob writes it
  std::vector<as::hw::StereoFrame> next(10);
  for (auto& f : next) REQUIRE(robot.rig().grab(f, 100ms) == DeviceStatus::ok);
  // The error of the direction from the left camera: the distortion moves the target radially
  // in the image, a bearing error; the range's error at the wide end is the disparity's
  // (0.5 px of the template's placement is 2 cm at 2.4 m), the same either way.
  const Eigen::Vector3d c = truth.cameras[0].centre();
  const auto bearing_error = [&](const Eigen::Vector3d& p) {
    return std::acos(std::min(1.0, (p - c).normalized().dot((truth.object_in_head - c).normalized())));
  };
  std::array<double, 2> at_start{}, tracked{};
  for (const bool undistort : {true, false}) {
    as::task::StereoTrackerParameters parameters;
    parameters.undistort = undistort;
    as::task::StereoTargetTracker tracker(parameters);
    REQUIRE(tracker.initialise(frame, robot.head().geometry(), square_at(seen[0], 32), square_at(seen[1], 32)));
    at_start[undistort ? 0 : 1] = bearing_error(tracker.filter().state().head<3>());
    for (const auto& f : next) CHECK(tracker.update(f, robot.head().geometry()).status == as::task::TargetStatus::stereo);
    tracked[undistort ? 0 : 1] = bearing_error(tracker.filter().state().head<3>());
  }
  WARN("target " << off_centre_px << " px off the centre at " << truth.object_in_head.norm()
                 << " m: bearing error undistorted " << at_start[0] << " rad (after 10 frames " << tracked[0]
                 << "), raw " << at_start[1] << " (" << tracked[1] << ")");
  CHECK(off_centre_px > 150.0);
  // 0.5 px is 1 mrad at 500 px; the distortion there moves the target by about 4 px.
  CHECK(at_start[0] < 0.002);
  CHECK(tracked[0] < 0.002);
  CHECK(at_start[1] > 3.0 * at_start[0]);
  CHECK(tracked[1] > 3.0 * tracked[0]);
}
