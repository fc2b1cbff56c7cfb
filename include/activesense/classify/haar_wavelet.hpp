#pragma once
/// \file
/// Local wavelet features of Grzegorzek et al. (2003), used by the paper's pose classifier
/// (section 2.2): the image is decomposed by the 2-D Haar transform down to scale s; each
/// 2^s x 2^s cell of the grid of local neighbourhoods gives the feature vector
///   c = (ln |b_s|, ln(|d_s,h| + |d_s,v| + |d_s,d|)),
/// the low-pass coefficient and the summed magnitudes of the three high-pass coefficients of
/// the last level.

#include <cmath>

#include <opencv2/core.hpp>

#include "activesense/core/check.hpp"

namespace activesense::classify {

/// The two feature planes of a region: `low` and `high`, one value per cell (CV_32F,
/// (rows >> s) x (cols >> s)). `image` is single-channel CV_32F with both sides multiples of
/// 2^s. Orthonormal Haar: b_s is 2^s times the cell's mean; `epsilon` keeps the logarithm finite.
inline void haar_cell_features(const cv::Mat& image, int scale, cv::Mat& low, cv::Mat& high,
                               float epsilon = 1e-3f) {
  core::require(scale >= 1 && scale <= 6, "scale", scale, "must be in [1, 6]");
  core::require(image.type() == CV_32FC1, "image type", image.type(), "must be CV_32FC1");
  const int cell = 1 << scale;
  core::require(image.rows % cell == 0 && image.cols % cell == 0 && !image.empty(), "image size",
                image.rows * image.cols, "must be a non-empty multiple of 2^scale in both directions");
  // Approximations down to scale s - 1 (orthonormal: each level sums 2x2 and halves).
  cv::Mat a = image;
  for (int level = 1; level < scale; ++level) {
    cv::Mat next(a.rows / 2, a.cols / 2, CV_32F);
    for (int y = 0; y < next.rows; ++y) {
      const float* r0 = a.ptr<float>(2 * y);
      const float* r1 = a.ptr<float>(2 * y + 1);
      float* out = next.ptr<float>(y);
      for (int x = 0; x < next.cols; ++x) out[x] = 0.5f * (r0[2 * x] + r0[2 * x + 1] + r1[2 * x] + r1[2 * x + 1]);
    }
    a = next;
  }
  // The last level: low-pass and the three details of each cell.
  low.create(image.rows / cell, image.cols / cell, CV_32F);
  high.create(low.size(), CV_32F);
  for (int y = 0; y < low.rows; ++y) {
    const float* r0 = a.ptr<float>(2 * y);
    const float* r1 = a.ptr<float>(2 * y + 1);
    float* lo = low.ptr<float>(y);
    float* hi = high.ptr<float>(y);
    for (int x = 0; x < low.cols; ++x) {
      const float p = r0[2 * x], q = r0[2 * x + 1], r = r1[2 * x], s = r1[2 * x + 1];
      const float b = 0.5f * (p + q + r + s);
      const float horizontal = 0.5f * (p + q - r - s), vertical = 0.5f * (p - q + r - s),
                  diagonal = 0.5f * (p - q - r + s);
      lo[x] = std::log(std::abs(b) + epsilon);
      hi[x] = std::log(std::abs(horizontal) + std::abs(vertical) + std::abs(diagonal) + epsilon);
    }
  }
}

}  // namespace activesense::classify
