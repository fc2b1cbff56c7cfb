#pragma once
// Test support: a generated turntable object with an exactly known pose: a vertical cylinder of
// radius R pixels whose surface carries a periodic texture in its angle, seen orthographically.
// Column x of the image shows the surface angle theta = pose + asin((x - cx) / R).

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

namespace activesense::test {

// A texture over (angle, height): a sum of sinusoids with integer angular frequencies, so it is
// periodic in the angle; `period_deg` 360 gives a non-symmetric object, 180 one that looks the
// same from opposite sides.
struct CylinderTexture {
  unsigned seed = 1;
  double period_deg = 360.0;
};

inline cv::Mat turntable_view(const CylinderTexture& texture, double pose_rad, int size = 128,
                              double background = 10.0) {
  cv::RNG rng(texture.seed);
  const int waves = 6;
  std::vector<double> kx(waves), ky(waves), phase(waves), amplitude(waves);
  const double base = 360.0 / texture.period_deg;
  for (int i = 0; i < waves; ++i) {
    kx[i] = base * double(rng.uniform(1, 5));
    ky[i] = rng.uniform(0.02, 0.12);
    phase[i] = rng.uniform(0.0, 6.28);
    amplitude[i] = rng.uniform(15.0, 35.0);
  }
  cv::Mat image(size, size, CV_32F, cv::Scalar(background));
  const double cx = 0.5 * (size - 1), radius = 0.4 * size;
  for (int y = int(0.1 * size); y < int(0.9 * size); ++y) {
    float* row = image.ptr<float>(y);
    for (int x = 0; x < size; ++x) {
      const double s = (x - cx) / radius;
      if (std::abs(s) >= 1.0) continue;
      const double theta = pose_rad + std::asin(s);
      double v = 140.0;
      for (int i = 0; i < waves; ++i) v += amplitude[i] * std::sin(kx[i] * theta + ky[i] * y + phase[i]);
      row[x] = float(v * (0.6 + 0.4 * std::sqrt(1.0 - s * s)));  // shading toward the rim
    }
  }
  cv::Mat out;
  image.convertTo(out, CV_8U);
  return out;
}

}  // namespace activesense::test
