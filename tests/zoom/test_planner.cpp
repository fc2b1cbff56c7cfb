#include "activesense/zoom/planner.hpp"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "support/zoom_scene.hpp"

using activesense::test::ZoomScene;
using activesense::zoom::ZoomPlannerParameters;
using activesense::zoom::ZoomStatus;

namespace {
const Eigen::Vector3d target(3.0, 0.1, -0.3);
}

TEST_CASE("planner: a certain target gets the longest focal lengths, an uncertain one wide angle", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  const auto certain = planner.plan(scene.input(target, 1e-5));
  REQUIRE(certain.status == ZoomStatus::ok);
  CHECK(certain.left_position == Approx(1000.0));
  CHECK(certain.right_position == Approx(1000.0));
  CHECK(certain.visibility.both > 0.999);
  const auto lost = planner.plan(scene.input(target, 2.0));
  REQUIRE(lost.ok());
  CHECK(lost.left_position == Approx(0.0).margin(1.0));
  CHECK(lost.right_position == Approx(0.0).margin(1.0));
}

TEST_CASE("planner: the choice moves monotonically with the uncertainty", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  double previous = std::numeric_limits<double>::infinity();
  int distinct = 0;
  for (double sigma = 0.001; sigma < 2.0; sigma *= 1.25) {
    const auto d = planner.plan(scene.input(target, sigma));
    REQUIRE(d.ok());
    INFO("sd " << sigma << " m: left " << d.left_position << ", right " << d.right_position << ", w1 "
               << d.visibility.both);
    REQUIRE(d.left_position <= previous + 1e-6);
    distinct += d.left_position < previous - 1.0;
    previous = d.left_position;
  }
  CHECK(distinct >= 5);  // it does move, through several levels
}

TEST_CASE("planner: the same choice in metres and in millimetres", "[zoom][planner]") {
  const ZoomScene metres(1.0), millimetres(1000.0);
  for (double sigma : {0.002, 0.02, 0.08, 0.3}) {
    const auto a = metres.planner().plan(metres.input(target, sigma));
    const auto b = millimetres.planner().plan(millimetres.input(target, sigma));
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK(a.left_position == Approx(b.left_position).margin(1e-6));
    CHECK(a.right_position == Approx(b.right_position).margin(1e-6));
  }
}

TEST_CASE("planner: with a pending classification the left zoom stays within the tolerance", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  for (double preferred : {150.0, 400.0, 777.0}) {
    for (double sigma : {0.001, 0.01, 0.05}) {
      auto in = scene.input(target, sigma);
      in.classifier = {true, preferred, 10.0, 1000.0};
      const auto d = planner.plan(in);
      REQUIRE(d.ok());
      CHECK(std::abs(d.left_position - preferred) <= 10.0 + 1e-9);
      // The right camera still zooms for tracking.
      in.classifier.pending = false;
      CHECK(d.right_position == Approx(planner.plan(in).right_position).margin(40.0));
    }
  }
}

TEST_CASE("planner: reachable steps, shared zoom, and the safety margins", "[zoom][planner]") {
  const ZoomScene scene;
  ZoomPlannerParameters<double> p;
  p.max_position_step = 50.0;
  auto in = scene.input(target, 1e-5, Eigen::Vector3d::Zero(), 300.0);
  const auto stepped = scene.planner(p).plan(in);
  REQUIRE(stepped.ok());
  CHECK(stepped.left_position == Approx(350.0));
  CHECK(stepped.right_position == Approx(350.0));

  p = {};
  p.shared_zoom = true;
  const auto shared = scene.planner(p).plan(scene.input(target, 0.03));
  REQUIRE(shared.ok());
  CHECK(shared.left_position == shared.right_position);

  // Inflating the covariance for visibility, or a floor on w1, zooms in less.
  const auto plain = scene.planner().plan(scene.input(target, 0.03));
  p = {};
  p.covariance_inflation = 2.0;
  const auto inflated = scene.planner(p).plan(scene.input(target, 0.03));
  p = {};
  p.min_visibility = 0.9999;
  const auto floored = scene.planner(p).plan(scene.input(target, 0.03));
  INFO("plain " << plain.left_position << " (w1 " << plain.visibility.both << "), inflated " << inflated.left_position
                << ", floored " << floored.left_position << " (w1 " << floored.visibility.both << ")");
  CHECK(inflated.left_position < plain.left_position - 1.0);
  CHECK(floored.left_position < plain.left_position - 1.0);
  CHECK(floored.visibility.both >= 0.9999);
}

TEST_CASE("planner: four visibility cases value one-camera observations", "[zoom][planner]") {
  const ZoomScene scene;
  ZoomPlannerParameters<double> p;
  p.cases = activesense::zoom::VisibilityCases::four;
  // Gaze well off the target: with four cases, an action that keeps one camera on it counts.
  const auto in = scene.input(target, 0.05, Eigen::Vector3d(0.0, 0.25, 0.0));
  const auto four = scene.planner(p).plan(in);
  const auto paper = scene.planner().plan(in);
  REQUIRE(four.ok());
  REQUIRE(paper.ok());
  CHECK(four.expected_gain >= paper.expected_gain - 1e-12);
}

TEST_CASE("planner: bad input is a status", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  auto in = scene.input(target, 0.05);
  in.position_covariance(0, 0) = -1.0;
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  in = scene.input(target, 0.05);
  in.position(1) = std::nan("");
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  in = scene.input(target, 0.05);
  in.position = Eigen::Vector3d(-3.0, 0.0, 0.0);
  CHECK(planner.plan(in).status == ZoomStatus::behind_cameras);
  in = scene.input(target, 0.05);
  in.left_position = std::numeric_limits<double>::infinity();
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  ZoomPlannerParameters<double> p;
  p.grid_size = 1;
  CHECK_THROWS_AS(scene.planner(p), activesense::core::InvalidArgument);
  p = {};
  p.max_position_step = 0.0;
  CHECK_THROWS_AS(scene.planner(p), activesense::core::InvalidArgument);
}

TEST_CASE("planner in float", "[zoom][planner]") {
  const activesense::geometry::StereoHead<float> head(0.3f);
  const auto lens = activesense::geometry::ZoomLensModelf::parametric({500, 500, 319.5f, 239.5f, 640, 480}, 10.0f);
  const activesense::zoom::ZoomPlanner<float> planner(head, lens, lens);
  activesense::zoom::ZoomPlanningInput<float> in;
  in.position = Eigen::Vector3f(3.0f, 0.1f, -0.3f);
  in.position_covariance = Eigen::Matrix3f::Identity() * 1e-8f;
  in.joints = head.fixate(in.position).joints;
  const auto certain = planner.plan(in);
  REQUIRE(certain.status == ZoomStatus::ok);
  CHECK(certain.left_position == Approx(1000.0f));
  in.position_covariance = Eigen::Matrix3f::Identity() * 4.0f;
  CHECK(planner.plan(in).left_position == Approx(0.0f).margin(1.0f));
}
