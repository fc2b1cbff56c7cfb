// The classifier's turntable views: every pose at every table place and gain, with masks.
#include <catch2/catch.hpp>

#include "activesense/sim/turntable_training.hpp"

namespace as = activesense;

TEST_CASE("turntable training: a view per pose, place and gain, the region's size, a mask of the object") {
  as::sim::TurntableTraining t;
  t.step_deg = 90;
  t.table_yaws_deg = {0.0, 180.0};
  t.gains = {1.0};
  t.region_px = 96;
  const auto views = as::sim::turntable_views(as::sim::WorldParameters{}, t);
  REQUIRE(views.size() == 8);
  for (std::size_t i = 0; i < views.size(); ++i) {
    CHECK(views[i].image.size() == cv::Size(96, 96));
    CHECK(views[i].mask.size() == cv::Size(96, 96));
    CHECK(views[i].object_class == 1);
    CHECK(views[i].pose_rad == Approx(as::core::deg_to_rad(90.0 * double(i % 4))));
    const int object = cv::countNonZero(views[i].mask);
    CHECK(object > 200);      // the object fills part of the region ...
    CHECK(object < 96 * 96);  // ... and the background the rest
  }
  // Other places in the room: other backgrounds behind the same pose.
  CHECK(cv::norm(views[0].image, views[4].image, cv::NORM_L1) > 0.0);
}

TEST_CASE("turntable training: bad parameters are refused") {
  as::sim::TurntableTraining t;
  t.step_deg = 0;
  CHECK_THROWS_AS(as::sim::turntable_views(as::sim::WorldParameters{}, t), as::core::InvalidArgument);
  t = {};
  t.gains = {};
  CHECK_THROWS_AS(as::sim::turntable_views(as::sim::WorldParameters{}, t), as::core::InvalidArgument);
  t = {};
  t.region_px = 100000;
  CHECK_THROWS_AS(as::sim::turntable_views(as::sim::WorldParameters{}, t), as::core::InvalidArgument);
}
