#include <catch2/catch.hpp>

#include "activesense/classify/haar_wavelet.hpp"
#include "activesense/core/error.hpp"

namespace as = activesense;

TEST_CASE("haar wavelet: cell features equal the direct formula of the orthonormal transform") {
  cv::Mat image(16, 24, CV_32F);
  cv::RNG rng(3);
  rng.fill(image, cv::RNG::UNIFORM, 0.0, 255.0);
  for (const int scale : {1, 2, 3}) {
    cv::Mat low, high;
    as::classify::haar_cell_features(image, scale, low, high);
    const int cell = 1 << scale, half = cell / 2;
    REQUIRE(low.rows == 16 / cell);
    REQUIRE(low.cols == 24 / cell);
    for (int y = 0; y < low.rows; ++y) {
      for (int x = 0; x < low.cols; ++x) {
        // b_s = 2^s * mean of the cell; the details from the sums of its four quadrants.
        double q[2][2] = {{0, 0}, {0, 0}};
        for (int v = 0; v < cell; ++v)
          for (int u = 0; u < cell; ++u) q[v / half][u / half] += image.at<float>(y * cell + v, x * cell + u);
        const double n = std::pow(2.0, scale);  // orthonormal scaling of a 2^s x 2^s sum
        const double b = (q[0][0] + q[0][1] + q[1][0] + q[1][1]) / n;
        const double h = std::abs(q[0][0] + q[0][1] - q[1][0] - q[1][1]) / n;
        const double v = std::abs(q[0][0] - q[0][1] + q[1][0] - q[1][1]) / n;
        const double d = std::abs(q[0][0] - q[0][1] - q[1][0] + q[1][1]) / n;
        CHECK(low.at<float>(y, x) == Approx(std::log(std::abs(b) + 1e-3)).epsilon(1e-5));
        CHECK(high.at<float>(y, x) == Approx(std::log(h + v + d + 1e-3)).epsilon(1e-4).margin(1e-4));
      }
    }
  }
}

TEST_CASE("haar wavelet: sizes that are not multiples of the cell are rejected") {
  cv::Mat low, high;
  CHECK_THROWS_AS(as::classify::haar_cell_features(cv::Mat::zeros(10, 16, CV_32F), 2, low, high),
                  as::core::InvalidArgument);
  CHECK_THROWS_AS(as::classify::haar_cell_features(cv::Mat::zeros(16, 16, CV_8U), 2, low, high),
                  as::core::InvalidArgument);
  CHECK_THROWS_AS(as::classify::haar_cell_features(cv::Mat(), 2, low, high), as::core::InvalidArgument);
}
