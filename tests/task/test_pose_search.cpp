// The pose search with a scripted classifier: it finds the region that scores best, turns the
// classifier's pose (relative to the line of sight) into one relative to the base's heading,
// and reports the classifier's failures and an axis out of view.
#include <catch2/catch.hpp>

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "activesense/geometry/stereo_head.hpp"
#include "activesense/task/pose_search.hpp"

namespace as = activesense;

namespace {

// Scores a region by how well a bright disc is centred in it (minus the squared offset of the
// bright pixels' centroid), and always says pose 0.3 rad, class 2. A region without bright
// pixels has the status `otherwise`.
class CentringClassifier final : public as::classify::PoseClassifier {
 public:
  as::classify::ClassifyStatus otherwise = as::classify::ClassifyStatus::invalid_image;
  mutable int calls = 0;
  void train(const std::vector<as::classify::TrainingView>&) override {}
  cv::Size region_size() const override { return {31, 31}; }
  as::classify::Classification classify(const cv::Mat& region) const override {
    ++calls;
    as::classify::Classification c;
    if (region.size() != region_size()) {
      c.status = as::classify::ClassifyStatus::wrong_size;
      return c;
    }
    const cv::Moments m = cv::moments(region > 200, true);
    if (m.m00 == 0.0) {
      c.status = otherwise;
      return c;
    }
    const double dx = m.m10 / m.m00 - 15.0, dy = m.m01 / m.m00 - 15.0;
    c.status = as::classify::ClassifyStatus::ok;
    c.hypotheses.push_back({2, 0.3, -(dx * dx + dy * dy), 1.0, {}});
    return c;
  }
};

// CentringClassifier searching misalignments of up to 2 px itself, as the wavelet classifier
// does: it reports the disc's offset (clamped to +-2 px) as the alignment and scores what is left.
class AligningClassifier final : public as::classify::PoseClassifier {
 public:
  void train(const std::vector<as::classify::TrainingView>&) override {}
  cv::Size region_size() const override { return {31, 31}; }
  as::classify::Classification classify(const cv::Mat& region) const override {
    as::classify::Classification c;
    const cv::Moments m = cv::moments(region > 200, true);
    if (region.size() != region_size() || m.m00 == 0.0) return c;
    const cv::Point2d d(m.m10 / m.m00 - 15.0, m.m01 / m.m00 - 15.0);
    const cv::Point2d offset(std::clamp(d.x, -2.0, 2.0), std::clamp(d.y, -2.0, 2.0));
    const cv::Point2d rest = d - offset;
    c.status = as::classify::ClassifyStatus::ok;
    c.hypotheses.push_back({2, 0.3, -rest.dot(rest), 1.0, {offset, 1.0}});
    return c;
  }
};

// The search's steps for a classifier without an alignment search of its own: the fine stage
// in steps of 3 px.
as::task::PoseSearchParameters fine_steps_of_3() {
  as::task::PoseSearchParameters p;
  p.fine_step_px = 3;
  return p;
}

struct Scene {
  as::geometry::StereoHead<double> head{0.3};
  as::geometry::PinholeIntrinsics<double> k{800, 800, 319.5, 239.5, 640, 480};
  as::geometry::CameraView<double> camera() const { return head.cameras({}, k, k).left; }
  // The image with a bright disc where `point` (head frame) projects, shifted by `offset_px`.
  cv::Mat image(const Eigen::Vector3d& point, const Eigen::Vector2d& offset_px) const {
    cv::Mat image(480, 640, CV_8U, cv::Scalar(40));
    const Eigen::Vector2d c = as::geometry::project(camera(), point).pixel + offset_px;
    cv::circle(image, cv::Point(int(std::lround(c.x())), int(std::lround(c.y()))), 6, cv::Scalar(255), cv::FILLED);
    return image;
  }
};

}  // namespace

TEST_CASE("pose search: the best region is found around the projection and its pose turned to the heading") {
  const Scene scene;
  const CentringClassifier classifier;
  const Eigen::Vector3d axis(1.0, 0.2, 0.0);
  const Eigen::Vector2d offset(-13.0, 7.0);  // the object's centre seen off the expected place
  const auto found = as::task::search_pose(classifier, scene.image(axis, offset), scene.camera(), axis, fine_steps_of_3());
  REQUIRE(found.ok());
  CHECK(found.in_view);
  const Eigen::Vector2d expected = as::geometry::project(scene.camera(), axis).pixel + offset;
  CHECK((found.centre_px - expected).norm() <= 1.5);
  CHECK(found.classification.best().object_class == 2);
  // The axis is on the viewing ray through the centre found, at the guess's range.
  const Eigen::Vector3d c = scene.camera().centre();
  CHECK((found.axis - c).norm() == Approx((axis - c).norm()));
  CHECK((as::geometry::project(scene.camera(), found.axis).pixel - found.centre_px).norm() < 1e-6);
  // The pose: the classifier's 0.3 rad plus the line of sight's bearing.
  const double sight = std::atan2(found.axis.y() - c.y(), found.axis.x() - c.x());
  CHECK(found.pose_rad == Approx(as::core::wrap_two_pi(0.3 + sight)));
  // Coarse (+-48 by 12, +-24 by 12: 9 x 5) then fine (+-12 by 3, +-6 by 3: 9 x 5) regions.
  CHECK(classifier.calls == 90);
  // The default's fine stage in steps of 5 px (+-10 by 5, +-5 by 5: 5 x 3).
  classifier.calls = 0;
  CHECK(as::task::search_pose(classifier, scene.image(axis, offset), scene.camera(), axis, {}).ok());
  CHECK(classifier.calls == 45 + 15);
}

TEST_CASE("pose search: the classifier's alignment places the object's centre between the search's steps") {
  const Scene scene;
  const Eigen::Vector3d axis(1.0, 0.2, 0.0);
  for (const Eigen::Vector2d& offset : {Eigen::Vector2d(-13.0, 7.0), Eigen::Vector2d(4.0, -9.0), Eigen::Vector2d(31.0, 2.0)}) {
    CAPTURE(offset.transpose());
    const cv::Mat image = scene.image(axis, offset);
    const Eigen::Vector2d disc = as::geometry::project(scene.camera(), axis).pixel + offset;
    const auto found = as::task::search_pose(AligningClassifier(), image, scene.camera(), axis, {});
    REQUIRE(found.ok());
    // The disc drawn at whole pixels: its centre within half a pixel of the projection.
    CHECK((found.centre_px - disc).norm() <= 0.75);
    CHECK((as::geometry::project(scene.camera(), found.axis).pixel - found.centre_px).norm() < 1e-6);
  }
}

TEST_CASE("pose search: the check refuses regions, the best accepted one is kept, and it is asked only for better ones") {
  const Scene scene;
  const CentringClassifier classifier;
  const Eigen::Vector3d axis(1.0, 0.2, 0.0);
  const Eigen::Vector2d offset(-13.0, 7.0);
  const cv::Mat image = scene.image(axis, offset);
  const Eigen::Vector2d disc = as::geometry::project(scene.camera(), axis).pixel + offset;
  // Refused: every region whose axis point projects within 8 px of the disc (as the right image
  // would refuse a region on the background, here the best ones).
  int asked = 0;
  const as::task::PoseCandidateCheck far_from_disc = [&](const Eigen::Vector3d& a) {
    ++asked;
    return (as::geometry::project(scene.camera(), a).pixel - disc).norm() > 8.0;
  };
  const auto found = as::task::search_pose(classifier, image, scene.camera(), axis, fine_steps_of_3(), far_from_disc);
  REQUIRE(found.ok());
  CHECK(found.accepted);
  const double kept = (found.centre_px - disc).norm();
  CHECK(kept > 8.0);
  CHECK(kept < 14.0);  // the best of those beyond 8 px (the fine grid's step is 3 px)
  CHECK(asked < 90);   // not every region: only those that beat the best accepted one
  CHECK(asked > 1);
  // Its axis is the point seen at its centre.
  CHECK((as::geometry::project(scene.camera(), found.axis).pixel - found.centre_px).norm() < 1e-6);

  // A check that refuses everything: the best region all the same, marked not accepted.
  const auto none = as::task::search_pose(classifier, image, scene.camera(), axis, fine_steps_of_3(),
                                          [](const Eigen::Vector3d&) { return false; });
  REQUIRE(none.ok());
  CHECK_FALSE(none.accepted);
  CHECK((none.centre_px - disc).norm() <= 1.5);
  // Without a check every region is accepted.
  CHECK(as::task::search_pose(classifier, image, scene.camera(), axis, {}).accepted);
}

TEST_CASE("pose search: a reach of zero classifies one region and the classifier's failure is reported") {
  const Scene scene;
  CentringClassifier classifier;
  const Eigen::Vector3d axis(1.0, 0.0, 0.1);
  as::task::PoseSearchParameters one;
  one.reach_x_px = one.reach_y_px = 0;
  auto found = as::task::search_pose(classifier, scene.image(axis, {0, 0}), scene.camera(), axis, one);
  CHECK(found.ok());
  CHECK(classifier.calls == 1);
  // Nothing bright anywhere: the classifier's status comes back.
  classifier.otherwise = as::classify::ClassifyStatus::empty_model;
  found = as::task::search_pose(classifier, cv::Mat(480, 640, CV_8U, cv::Scalar(40)), scene.camera(), axis, {});
  CHECK(found.in_view);
  CHECK_FALSE(found.ok());
  CHECK(found.classification.status == as::classify::ClassifyStatus::empty_model);
  CHECK(std::isnan(found.pose_rad));
}

TEST_CASE("pose search: an axis behind the camera is not in view, and nothing is classified") {
  const Scene scene;
  const CentringClassifier classifier;
  const auto found = as::task::search_pose(classifier, cv::Mat(480, 640, CV_8U, cv::Scalar(40)), scene.camera(),
                                           Eigen::Vector3d(-1.0, 0.0, 0.0), {});
  CHECK_FALSE(found.in_view);
  CHECK_FALSE(found.ok());
  CHECK(classifier.calls == 0);
}

TEST_CASE("pose search: regions at the image border are replicated to the classifier's size") {
  const cv::Mat image(40, 50, CV_8U, cv::Scalar(7));
  const cv::Mat region = as::task::region_around(image, {1.0, 1.0}, {31, 31});
  CHECK(region.size() == cv::Size(31, 31));
  CHECK(cv::countNonZero(region != 7) == 0);
  CHECK(as::task::region_around(image, {-100.0, 10.0}, {31, 31}).empty());
}
