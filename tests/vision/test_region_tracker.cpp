#include "activesense/vision/region_tracker.hpp"

#include <catch2/catch.hpp>

#include "activesense/vision/roi_pyramid.hpp"
#include "support/synthetic_frames.hpp"

using activesense::vision::LevelTemplate;
using activesense::vision::RegionTrackerParameters;

namespace {
const cv::Point2d region_anchor(320.0, 240.0);
}

TEST_CASE("region tracker: one level recovers a sub-pixel translation and a scale", "[vision][region_tracker]") {
  const cv::Mat tex = activesense::test::texture();
  const cv::Mat reference = activesense::test::render(tex, region_anchor, {0, 0}, 1.0, tex.size());
  LevelTemplate t;
  t.configure(48, 48);
  REQUIRE(t.build(reference, cv::Point(0, 0), float(region_anchor.x), float(region_anchor.y), true));
  const cv::Mat moved = activesense::test::render(tex, region_anchor, {1.3, -0.7}, 1.02, tex.size());
  const auto r = t.track(moved, cv::Point(0, 0), float(region_anchor.x), float(region_anchor.y), 1.0f, RegionTrackerParameters{});
  CHECK(r.finite);
  CHECK(r.inside);
  CHECK(r.ux == Approx(region_anchor.x + 1.3).margin(0.02));
  CHECK(r.uy == Approx(region_anchor.y - 0.7).margin(0.02));
  CHECK(r.scale == Approx(1.02).margin(1e-3));
  CHECK(t.zncc(moved, cv::Point(0, 0), r.ux, r.uy, r.scale) > 0.99f);
}

TEST_CASE("region tracker: a gain and bias change does not move the estimate", "[vision][region_tracker]") {
  const cv::Mat tex = activesense::test::texture();
  const cv::Mat reference = activesense::test::render(tex, region_anchor, {0, 0}, 1.0, tex.size());
  LevelTemplate t;
  t.configure(32, 32);
  REQUIRE(t.build(reference, cv::Point(0, 0), float(region_anchor.x), float(region_anchor.y), true));
  const cv::Mat brighter = activesense::test::render(tex, region_anchor, {0.4, 0.2}, 1.0, tex.size(), 1.3, -25.0);
  const auto r = t.track(brighter, cv::Point(0, 0), float(region_anchor.x), float(region_anchor.y), 1.0f, RegionTrackerParameters{});
  CHECK(r.ux == Approx(region_anchor.x + 0.4).margin(0.05));
  CHECK(r.uy == Approx(region_anchor.y + 0.2).margin(0.05));
  CHECK(r.rms_residual < 1.0f);  // after fitting gain and bias
}

TEST_CASE("region tracker: a flat region is refused, the border is reported", "[vision][region_tracker]") {
  const cv::Mat flat(100, 100, CV_32F, cv::Scalar(100.0f));
  LevelTemplate t;
  t.configure(16, 16);
  CHECK_FALSE(t.build(flat, cv::Point(0, 0), 50.0f, 50.0f, true));
  const cv::Mat tex = activesense::test::texture();
  CHECK_FALSE(t.build(tex, cv::Point(0, 0), 3.0f, 50.0f, true));  // the template leaves the image
  CHECK_THROWS_AS(t.configure(1, 16), activesense::core::InvalidArgument);
}
