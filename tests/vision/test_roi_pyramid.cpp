#include "activesense/vision/roi_pyramid.hpp"

#include <opencv2/imgproc.hpp>
#include <catch2/catch.hpp>

using activesense::vision::RoiPyramid;

TEST_CASE("roi pyramid: levels match cv::pyrDown and keep p_l = p_0 / 2^l", "[vision][roi_pyramid]") {
  cv::Mat image(200, 300, CV_32F);
  cv::randu(image, 0.0f, 255.0f);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.5);
  RoiPyramid pyramid;
  pyramid.configure(3, cv::Size(64, 64));
  REQUIRE(pyramid.build(image, cv::Point(101, 50), cv::Size(64, 64)));
  CHECK(pyramid.origin(0) == cv::Point(100, 48));  // snapped to a multiple of 4
  CHECK(pyramid.origin(2) == cv::Point(25, 12));
  // Away from the region's border, level 1 equals cv::pyrDown of the whole image.
  cv::Mat full1, full2;
  cv::pyrDown(image, full1);
  cv::pyrDown(full1, full2);
  double worst1 = 0.0, worst2 = 0.0;
  for (int r = 4; r < 28; ++r)
    for (int c = 4; c < 28; ++c)
      worst1 = std::max(worst1, double(std::abs(pyramid.level(1).at<float>(r, c) - full1.at<float>(24 + r, 50 + c))));
  for (int r = 3; r < 13; ++r)
    for (int c = 3; c < 13; ++c)
      worst2 = std::max(worst2, double(std::abs(pyramid.level(2).at<float>(r, c) - full2.at<float>(12 + r, 25 + c))));
  CHECK(worst1 < 1e-3);
  CHECK(worst2 < 1e-3);
}

TEST_CASE("roi pyramid: borders, bad input and capacity", "[vision][roi_pyramid]") {
  cv::Mat image(50, 60, CV_8U, cv::Scalar(7));
  RoiPyramid pyramid;
  pyramid.configure(2, cv::Size(32, 32));
  REQUIRE(pyramid.build(image, cv::Point(-10, -10), cv::Size(32, 32)));  // outside: the border repeats
  CHECK(pyramid.level(0).at<float>(0, 0) == 7.0f);
  CHECK(pyramid.level(1).at<float>(0, 0) == Approx(7.0f));
  CHECK_FALSE(pyramid.build(cv::Mat(), cv::Point(0, 0), cv::Size(8, 8)));
  CHECK_FALSE(pyramid.build(cv::Mat(10, 10, CV_16U), cv::Point(0, 0), cv::Size(8, 8)));
  CHECK_FALSE(pyramid.build(image, cv::Point(0, 0), cv::Size(64, 64)));
  CHECK_THROWS_AS(pyramid.configure(0, cv::Size(8, 8)), activesense::core::InvalidArgument);
}
