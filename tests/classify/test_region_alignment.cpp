// The searched misalignments of a region (region_alignment.hpp) and the robot's views made from
// turntable views (view_perturbation.hpp): exact where the resampling is exact (whole pixels).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "activesense/classify/region_alignment.hpp"
#include "activesense/classify/view_perturbation.hpp"
#include "activesense/core/error.hpp"
#include "support/turntable.hpp"

namespace as = activesense;
using as::classify::AlignmentSearch;
using as::classify::RegionAlignment;

namespace {

// `image` (CV_32F) with its content moved by (dx, dy) whole pixels, the border replicated.
cv::Mat moved(const cv::Mat& image, int dx, int dy) {
  cv::Mat out;
  const cv::Matx23d shift(1, 0, dx, 0, 1, dy);
  cv::warpAffine(image, out, shift, image.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  return out;
}

double max_difference(const cv::Mat& a, const cv::Mat& b, const cv::Rect& inside) {
  double value = 0.0;
  cv::minMaxLoc(cv::abs(a(inside) - b(inside)), nullptr, &value);
  return value;
}

}  // namespace

TEST_CASE("region alignment: the search's alignments, the aligned one first, each once") {
  const AlignmentSearch search{2, 0.03, 1, 1.5};
  const auto all = search.alignments();
  REQUIRE(all.size() == 5u * 5u * 3u);
  CHECK(all.front().offset_px == cv::Point2d(0, 0));
  CHECK(all.front().scale == 1.0);
  std::set<std::tuple<double, double, double>> seen;
  for (const auto& a : all) {
    seen.insert({a.offset_px.x, a.offset_px.y, a.scale});
    CHECK(std::abs(a.offset_px.x) <= 2.0);
    CHECK(std::abs(a.scale - 1.0) <= 0.03 + 1e-12);
  }
  CHECK(seen.size() == all.size());
  CHECK(AlignmentSearch::none().alignments().size() == 1u);
  CHECK_FALSE(AlignmentSearch::none().searches());
  CHECK(search.searches());
  // The displacement: the offset, and the scale at the region's edge (3 % of 64 px = 1.92 px).
  CHECK(as::classify::squared_displacement_px({{3, 4}, 1.0}, 128) == Approx(25.0));
  CHECK(as::classify::squared_displacement_px({{0, 0}, 1.03}, 128) == Approx(1.92 * 1.92));
}

TEST_CASE("region alignment: parameters out of range are refused") {
  const auto refused = [](AlignmentSearch s, const char* name) {
    CHECK_THROWS_AS(s.validate(), as::core::InvalidArgument);
    CHECK_THROWS_WITH(s.validate(), Catch::Contains(name));
  };
  refused({9, 0.03, 1, 1.5}, "shift_px");
  refused({-1, 0.03, 1, 1.5}, "shift_px");
  refused({2, 0.03, 5, 1.5}, "scale_steps");
  refused({2, 0.0, 1, 1.5}, "scale_step");
  refused({2, std::nan(""), 1, 1.5}, "scale_step");
  refused({2, 0.2, 3, 1.5}, "scale_step");  // a scale of 0.4
  refused({2, 0.03, 1, 0.0}, "prior_sd_px");
  refused({2, 0.03, 1, std::numeric_limits<double>::infinity()}, "prior_sd_px");
  CHECK_NOTHROW(AlignmentSearch{}.validate());
}

TEST_CASE("region alignment: the aligned region undoes a whole-pixel offset exactly and a scale closely") {
  cv::Mat view;
  as::test::turntable_view({4, 360.0}, 0.7).convertTo(view, CV_32F);
  const cv::Rect inside(8, 8, 112, 112);  // away from the replicated border
  // The object moved by (2, -1): the alignment that says so brings it back, pixel for pixel.
  const cv::Mat off = moved(view, 2, -1);
  CHECK(max_difference(as::classify::aligned_region(off, {{2, -1}, 1.0}), view, inside) == 0.0);
  CHECK(max_difference(as::classify::aligned_region(off, {{0, 0}, 1.0}), view, inside) > 50.0);
  // The aligned alignment is the region itself.
  CHECK(as::classify::aligned_region(view, {}).data == view.data);
  // The object 4 % larger about the centre: aligned back within the bilinear resampling's error
  // (measured mean 1.1 grey levels where unaligned it differs by 14).
  cv::Mat larger;
  const cv::Point2f centre(63.5f, 63.5f);
  cv::warpAffine(view, larger, cv::getRotationMatrix2D(centre, 0.0, 1.04), view.size(), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  const double back = cv::mean(cv::abs(as::classify::aligned_region(larger, {{0, 0}, 1.04}) - view)(inside))[0];
  const double unaligned = cv::mean(cv::abs(larger - view)(inside))[0];
  INFO("aligned back " << back << ", unaligned " << unaligned);
  CHECK(back < 0.25 * unaligned);
}

TEST_CASE("view perturbation: the same seed gives the same view, none gives the view, bad input is refused") {
  const cv::Mat view = as::test::turntable_view({4, 360.0}, 0.7);
  const as::classify::ViewPerturbation p;
  const cv::Mat a = as::classify::perturbed_view(view, p, 7), b = as::classify::perturbed_view(view, p, 7);
  CHECK(cv::countNonZero(a != b) == 0);
  CHECK(cv::countNonZero(a != as::classify::perturbed_view(view, p, 8)) > 0);
  CHECK(a.type() == CV_8UC1);
  CHECK(a.size() == view.size());
  const cv::Mat same = as::classify::perturbed_view(view, {0.0, 0.0, 0.0, 0.0}, 7);
  CHECK(cv::countNonZero(same != view) == 0);
  CHECK_THROWS_WITH(as::classify::perturbed_view(cv::Mat(), p, 1), Catch::Contains("view type"));
  CHECK_THROWS_WITH(as::classify::perturbed_view(cv::Mat::zeros(8, 8, CV_32F), p, 1), Catch::Contains("view type"));
  CHECK_THROWS_WITH(as::classify::perturbed_view(view, {3.0, 0.6, 0.1, 1.0}, 1), Catch::Contains("scale"));
  CHECK_THROWS_WITH(as::classify::perturbed_view(view, {std::nan(""), 0.05, 0.1, 1.0}, 1), Catch::Contains("shift_px"));
}
