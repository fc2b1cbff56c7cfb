// The head's URDF against geometry::StereoHead: parsed by ROS's own parser (liburdf), its chain
// of joints from the head frame to each optical frame gives the same camera pose as
// head_from_camera at any joint angles, with ideal and with calibrated (turned, shifted) mounts.
#include <catch2/catch.hpp>

#include <urdf/model.h>

#include "activesense/core/error.hpp"
#include "activesense/ros/head_description.hpp"

namespace as = activesense;
using Isometry = as::geometry::StereoHead<double>::Isometry;

namespace {

Isometry to_isometry(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  Isometry result = Isometry::Identity();
  result.linear() = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
  result.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return result;
}

// The pose of `link` in the root link, the revolute joints at `angles` (by joint name): URDF's
// rule, parent -> origin -> rotation about the axis by the joint's position.
Isometry root_from_link(const urdf::Model& model, const std::string& link,
                        const std::map<std::string, double>& angles) {
  Isometry pose = Isometry::Identity();
  for (auto l = model.getLink(link); l && l->parent_joint; l = model.getLink(l->parent_joint->parent_link_name)) {
    const auto& joint = *l->parent_joint;
    Isometry step = to_isometry(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::REVOLUTE) {
      const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      step.rotate(Eigen::AngleAxisd(angles.at(joint.name), axis));
    } else {
      REQUIRE(joint.type == urdf::Joint::FIXED);
    }
    pose = step * pose;
  }
  return pose;
}

urdf::Model parse(const std::string& xml) {
  urdf::Model model;
  REQUIRE(model.initString(xml));
  return model;
}

void check_chain(const as::geometry::StereoHead<double>& head) {
  const urdf::Model model = parse(as::ros::head_urdf(head));
  const as::ros::HeadLinks links;
  const as::ros::HeadJointNames names;
  for (const auto& q : {as::geometry::HeadJointState<double>{0.0, 0.0, 0.0},
                        as::geometry::HeadJointState<double>{0.3, -0.2, 0.25},
                        as::geometry::HeadJointState<double>{-0.9, 0.7, -0.6}}) {
    const std::map<std::string, double> angles{
        {names.tilt, q.tilt_rad}, {names.vergence_left, q.vergence_left_rad}, {names.vergence_right, q.vergence_right_rad}};
    for (const auto side : {as::geometry::Side::left, as::geometry::Side::right}) {
      const auto& optical = links.optical[side == as::geometry::Side::left ? 0 : 1];
      const Isometry expected = head.head_from_camera(side, q);
      const Isometry urdf_pose = root_from_link(model, optical, angles);
      INFO(optical << " at tilt " << q.tilt_rad);
      CHECK((urdf_pose.matrix() - expected.matrix()).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

}  // namespace

TEST_CASE("head URDF: ROS's parser reads it and its chain is StereoHead's kinematics") {
  as::geometry::HeadJointLimits<double> limits;
  limits.tilt_min_rad = -1.0;
  limits.tilt_max_rad = 0.8;
  const as::geometry::StereoHead<double> ideal(0.30, limits);
  const urdf::Model model = parse(as::ros::head_urdf(ideal));
  CHECK(model.getName() == "activesense_head");
  CHECK(model.getRoot()->name == "activesense_head");
  const auto tilt = model.getJoint("head_tilt");
  REQUIRE(tilt);
  CHECK(tilt->type == urdf::Joint::REVOLUTE);
  CHECK(tilt->limits->lower == -1.0);
  CHECK(tilt->limits->upper == 0.8);
  CHECK(tilt->limits->velocity == Approx(M_PI / 2));
  for (const char* name : {"head_vergence_left", "head_vergence_right"}) {
    const auto joint = model.getJoint(name);
    REQUIRE(joint);
    CHECK(joint->parent_link_name == "activesense_tilt_link");
    CHECK(joint->limits->lower == Approx(-M_PI / 4));
    CHECK(joint->limits->upper == Approx(M_PI / 4));
  }
  CHECK(model.getLink("left_camera_optical_frame"));
  CHECK(model.getLink("right_camera_optical_frame"));
  check_chain(ideal);

  // A calibrated head: each camera turned and shifted on its vergence link.
  Isometry left = Isometry::Identity(), right = Isometry::Identity();
  left.rotate(Eigen::AngleAxisd(0.02, Eigen::Vector3d(0.3, -1.0, 0.5).normalized()));
  left.pretranslate(Eigen::Vector3d(0.004, -0.002, 0.001));
  right.rotate(Eigen::AngleAxisd(-0.035, Eigen::Vector3d(1.0, 0.2, 0.1).normalized()));
  right.pretranslate(Eigen::Vector3d(-0.003, 0.001, 0.002));
  check_chain(as::geometry::StereoHead<double>(0.25, limits, left, right));
  // A mount turned by 90 degrees about y (URDF's pitch at its singular point).
  Isometry upright = Isometry::Identity();
  upright.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  upright.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  check_chain(as::geometry::StereoHead<double>(0.25, limits, upright, Isometry::Identity()));
}

TEST_CASE("head URDF: a prefix names every link, bad names and limits are refused") {
  const as::geometry::StereoHead<double> head(0.30);
  as::ros::HeadDescriptionOptions options;
  options.links = options.links.with_prefix("robot2/");
  const urdf::Model model = parse(as::ros::head_urdf(head, options));
  CHECK(model.getRoot()->name == "robot2/activesense_head");
  CHECK(model.getLink("robot2/left_camera_optical_frame"));
  CHECK(model.getJoint("head_tilt")->child_link_name == "robot2/activesense_tilt_link");

  using Catch::Matchers::Contains;
  options.links.optical[1] = "right\"/><link name=\"x";
  CHECK_THROWS_WITH(as::ros::head_urdf(head, options), Contains("must be letters, digits"));
  options = {};
  options.joints.tilt = "";
  CHECK_THROWS_AS(as::ros::head_urdf(head, options), as::core::InvalidArgument);
  options = {};
  options.max_joint_speed_rad_s = 0.0;
  CHECK_THROWS_AS(as::ros::head_urdf(head, options), as::core::InvalidArgument);
  as::geometry::HeadJointLimits<double> unbounded;
  unbounded.vergence_max_rad = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(as::ros::head_urdf(as::geometry::StereoHead<double>(0.30, unbounded)), Contains("vergence_max_rad"));
}
