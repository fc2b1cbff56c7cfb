// The stereo patch match: exact shifts found, scaled patches mapped, weak or impossible
// matches refused.
#include <catch2/catch.hpp>

#include <Eigen/Core>

#include "activesense/vision/stereo_match.hpp"
#include "support/synthetic_frames.hpp"

namespace as = activesense;

namespace {

cv::Mat as_u8(const cv::Mat& f) {
  cv::Mat u;
  f.convertTo(u, CV_8U);
  return u;
}

}  // namespace

TEST_CASE("stereo match: a patch of an image shifted by whole pixels is found exactly") {
  const cv::Mat tex = as::test::texture();
  const cv::Size size(320, 240);
  const cv::Mat left = as_u8(as::test::render(tex, {160, 120}, {0, 0}, 1.0, size));
  const cv::Mat right = as_u8(as::test::render(tex, {160, 120}, {-17, 3}, 1.0, size));
  const cv::Rect box(140, 100, 32, 32);
  const auto m = as::vision::match_patch(left, box, 1.0, right, cv::Rect(0, 0, size.width, size.height), 0.9);
  REQUIRE(m);
  CHECK(m->top_left.x == 140 - 17);
  CHECK(m->top_left.y == 100 + 3);
  CHECK(m->zncc > 0.99);
  // The same within a window around the guess; a window that misses the place finds worse or none.
  const auto near = as::vision::match_patch(left, box, 1.0, right, cv::Rect(100, 80, 80, 80), 0.9);
  REQUIRE(near);
  CHECK(near->top_left == m->top_left);
  const auto elsewhere = as::vision::match_patch(left, box, 1.0, right, cv::Rect(200, 150, 60, 60), 0.9);
  CHECK_FALSE(elsewhere);
}

TEST_CASE("stereo match: a patch seen at another focal length is scaled before matching") {
  const cv::Mat tex = as::test::texture();
  const cv::Size size(320, 240);
  const cv::Point2d patch_anchor(160, 120);
  const cv::Mat left = as_u8(as::test::render(tex, patch_anchor, {0, 0}, 1.0, size));
  const cv::Mat right = as_u8(as::test::render(tex, patch_anchor, {5, -2}, 1.5, size));
  const cv::Rect box(150, 110, 24, 24);
  const auto m = as::vision::match_patch(left, box, 1.5, right, cv::Rect(0, 0, size.width, size.height), 0.8);
  REQUIRE(m);
  // The left point p is seen at patch_anchor + shift + 1.5 (p - patch_anchor) in the right image.
  const Eigen::Vector2d p(162.0, 122.0);
  const Eigen::Vector2d seen = Eigen::Vector2d(m->top_left.x, m->top_left.y) + 1.5 * (p - Eigen::Vector2d(box.x, box.y));
  const Eigen::Vector2d truth(patch_anchor.x + 5 + 1.5 * (p.x() - patch_anchor.x), patch_anchor.y - 2 + 1.5 * (p.y() - patch_anchor.y));
  CHECK((seen - truth).norm() < 1.0);
}

TEST_CASE("stereo match: no texture, tiny or outside patches, other types and bad scales give none") {
  const cv::Mat flat(240, 320, CV_8U, cv::Scalar(90));
  const cv::Mat tex = as_u8(as::test::render(as::test::texture(), {160, 120}, {0, 0}, 1.0, {320, 240}));
  const cv::Rect all(0, 0, 320, 240);
  CHECK_FALSE(as::vision::match_patch(tex, {100, 100, 32, 32}, 1.0, flat, all, 0.5));
  CHECK_FALSE(as::vision::match_patch(tex, {100, 100, 6, 32}, 1.0, tex, all, 0.5));        // too narrow
  CHECK_FALSE(as::vision::match_patch(tex, {315, 100, 32, 32}, 1.0, tex, all, 0.5));       // clipped to 5 px
  CHECK_FALSE(as::vision::match_patch(tex, {-100, -100, 32, 32}, 1.0, tex, all, 0.5));     // outside
  CHECK_FALSE(as::vision::match_patch(tex, {100, 100, 32, 32}, 0.2, tex, all, 0.5));       // scaled to 6 px
  CHECK_FALSE(as::vision::match_patch(tex, {100, 100, 32, 32}, std::nan(""), tex, all, 0.5));
  CHECK_FALSE(as::vision::match_patch(tex, {100, 100, 32, 32}, -1.0, tex, all, 0.5));
  CHECK_FALSE(as::vision::match_patch(tex, {100, 100, 32, 32}, 1.0, tex, {0, 0, 20, 20}, 0.5));  // window too small
  CHECK_FALSE(as::vision::match_patch(tex, {100, 100, 32, 32}, 1.0, cv::Mat(), all, 0.5));
  cv::Mat f;
  tex.convertTo(f, CV_32F);
  CHECK_FALSE(as::vision::match_patch(tex, {100, 100, 32, 32}, 1.0, f, all, 0.5));
  // The patch against itself, as a control: found where it is.
  const auto self = as::vision::match_patch(tex, {100, 100, 32, 32}, 1.0, tex, all, 0.99);
  REQUIRE(self);
  CHECK(self->top_left == cv::Point2d(100, 100));
}
