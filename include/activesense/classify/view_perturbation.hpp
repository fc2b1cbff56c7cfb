#pragma once
/// \file
/// A robot's view made from a turntable view, to evaluate a classifier as the task uses it
/// (issue #19, item 7): the paper trains on the turntable and classifies the robot's views, in
/// which the object is never where and as large as in training, nor lit the same. The view is
/// moved by a random offset, scaled about its centre, its gain changed and noise added.

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/core/check.hpp"

namespace activesense::classify {

/// The perturbation's extent: offsets uniform in +-shift_px in x and y, scales uniform in
/// 1 +- scale, gains uniform in 1 +- gain, normal pixel noise of deviation noise_sd.
struct ViewPerturbation {
  double shift_px = 3.0;
  double scale = 0.05;
  double gain = 0.15;
  double noise_sd = 3.0;

  void validate() const {
    core::require(shift_px >= 0.0 && shift_px <= 1e3, "shift_px", shift_px, "must be in [0, 1000]");
    core::require(scale >= 0.0 && scale < 0.5, "scale", scale, "must be in [0, 0.5)");
    core::require(gain >= 0.0 && gain < 1.0, "gain", gain, "must be in [0, 1)");
    core::require(noise_sd >= 0.0 && noise_sd <= 1e3, "noise_sd", noise_sd, "must be in [0, 1000]");
  }
};

/// `view` (8-bit, one channel) perturbed as `perturbation` says, drawn from `seed` (the same view
/// and seed give the same image); bilinear, the border replicated; 8-bit out.
inline cv::Mat perturbed_view(const cv::Mat& view, const ViewPerturbation& perturbation, std::uint64_t seed) {
  perturbation.validate();
  core::require(!view.empty() && view.type() == CV_8UC1, "view type", view.type(), "must be non-empty CV_8UC1");
  cv::RNG rng(seed);
  const auto& p = perturbation;
  const double scale = rng.uniform(1.0 - p.scale, 1.0 + p.scale);
  const double dx = rng.uniform(-p.shift_px, p.shift_px), dy = rng.uniform(-p.shift_px, p.shift_px);
  const double gain = rng.uniform(1.0 - p.gain, 1.0 + p.gain);
  const cv::Point2f centre(0.5f * float(view.cols - 1), 0.5f * float(view.rows - 1));
  cv::Mat warp = cv::getRotationMatrix2D(centre, 0.0, scale);
  warp.at<double>(0, 2) += dx;
  warp.at<double>(1, 2) += dy;
  cv::Mat moved;
  cv::warpAffine(view, moved, warp, view.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Mat noise(moved.size(), CV_32F), out;
  rng.fill(noise, cv::RNG::NORMAL, 0.0, p.noise_sd);
  moved.convertTo(moved, CV_32F, gain);
  cv::Mat(moved + noise).convertTo(out, CV_8U);
  return out;
}

}  // namespace activesense::classify
