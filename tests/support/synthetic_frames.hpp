#pragma once
// Test support: frames with exact ground truth, rendered from a textured image (Klimt.pgm of the
// shared data when found, a procedural texture otherwise) by a known translation and scale.

#include <cmath>
#include <random>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace activesense::test {

// A smooth texture (float, 0..255): Klimt.pgm when available, else a sum of random sinusoids.
inline cv::Mat texture() {
  cv::Mat image;
  const std::string path = std::string(ACTIVESENSE_DATA_DIR) + "/Klimt.pgm";
  if (!std::string(ACTIVESENSE_DATA_DIR).empty()) image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  cv::Mat f;
  if (image.empty()) {
    // Noise smoothed at three scales and summed: texture at every scale, like a natural image,
    // and no period (sums of sinusoids alias and repeat).
    f = cv::Mat::zeros(480, 640, CV_32F);
    cv::RNG rng(1);
    for (const double sigma : {2.0, 6.0, 16.0}) {
      cv::Mat noise(480, 640, CV_32F);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
      cv::GaussianBlur(noise, noise, cv::Size(0, 0), sigma);
      cv::Scalar mean, sd;
      cv::meanStdDev(noise, mean, sd);
      f += noise * (25.0 / sd[0]);
    }
    f += 128.0;
  } else {
    image.convertTo(f, CV_32F);
  }
  cv::GaussianBlur(f, f, cv::Size(0, 0), 1.0);
  return f;
}

// The texture moved so that its point `anchor` lands at `anchor + shift`, scaled by `scale`
// about it: the frame's point q shows the texture at anchor + (q - anchor - shift) / scale.
// Rendered like a camera: at 4x the frame's resolution, then averaged over each pixel's area,
// so that every frame has the same pixel blur whatever the scale.
inline cv::Mat render(const cv::Mat& tex, const cv::Point2d& anchor, const cv::Point2d& shift, double scale,
                      cv::Size size, double gain = 1.0, double bias = 0.0) {
  constexpr int k = 4;
  // Fine pixel (X, Y) has its centre at frame point ((X + 0.5) / k - 0.5, ...).
  const double a = scale * k, b = (k - 1) / 2.0;
  cv::Mat m = (cv::Mat_<double>(2, 3) << a, 0.0, k * (anchor.x + shift.x - scale * anchor.x) + b, 0.0, a,
               k * (anchor.y + shift.y - scale * anchor.y) + b);
  cv::Mat fine, out;
  cv::warpAffine(tex, fine, m, cv::Size(size.width * k, size.height * k), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  cv::resize(fine, out, size, 0.0, 0.0, cv::INTER_AREA);
  out = out * gain + bias;
  return out;
}

}  // namespace activesense::test
