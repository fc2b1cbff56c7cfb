#pragma once
/// \file
/// Small misalignments of a classified region (ours, issue #19 item 7). A robot's view of the
/// object is never the turntable's: the object sits a few pixels off the region's centre and
/// looks a few percent larger or smaller than in training, where the paper's classifier compares
/// cell by cell. A classifier that searches over such misalignments classifies the region
/// resampled as if each alignment were true and keeps the best (WaveletPoseClassifier does).

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/core/check.hpp"

namespace activesense::classify {

/// Where the object lies in a region against the training views: its centre `offset_px` from
/// the region's centre (x right, y down) and `scale` times as large.
struct RegionAlignment {
  cv::Point2d offset_px{0.0, 0.0};
  double scale = 1.0;
};

/// How far a misalignment moves the region's content: the squared displacement, in pixels, of
/// the offset and of the scale at the edge of a region region_px wide.
inline double squared_displacement_px(const RegionAlignment& a, int region_px) {
  const double edge = (a.scale - 1.0) * 0.5 * region_px;
  return a.offset_px.x * a.offset_px.x + a.offset_px.y * a.offset_px.y + edge * edge;
}

/// The misalignments searched: every whole-pixel offset within +-shift_px in x and y, at the
/// scales 1 + k scale_step for k in [-scale_steps, scale_steps]. shift_px = scale_steps = 0
/// searches nothing (the paper's classifier). The misalignment's prior is a normal density of
/// the displacement (squared_displacement_px) with deviation prior_sd_px: without it an offset
/// stands in for a turn of the object (its texture moves as it turns) and a view between two
/// training poses is taken for the nearer one, shifted. 1.5 px is about the deviation of the
/// misalignments a robot's view has (eval_pose --perturb: offsets uniform in +-3 px, sd 1.7 px).
struct AlignmentSearch {
  int shift_px = 2;
  double scale_step = 0.03;
  int scale_steps = 1;
  double prior_sd_px = 1.5;

  void validate() const {
    core::require(shift_px >= 0 && shift_px <= 8, "shift_px", shift_px, "must be in [0, 8]");
    core::require(scale_steps >= 0 && scale_steps <= 4, "scale_steps", scale_steps, "must be in [0, 4]");
    core::require(std::isfinite(scale_step) && scale_step > 0.0 && scale_step * scale_steps < 0.5, "scale_step",
                  scale_step, "must be positive with scale_step * scale_steps below 0.5");
    core::require(prior_sd_px > 0.0 && std::isfinite(prior_sd_px), "prior_sd_px", prior_sd_px, "must be positive");
  }
  /// Searches nothing: only the aligned region is classified.
  static AlignmentSearch none() { return {0, 0.03, 0, 1.5}; }
  bool searches() const { return shift_px > 0 || scale_steps > 0; }

  /// Every searched alignment, the aligned one (offset 0, scale 1) first; then by scale, row
  /// and column.
  std::vector<RegionAlignment> alignments() const {
    std::vector<RegionAlignment> out{RegionAlignment{}};
    for (int k = -scale_steps; k <= scale_steps; ++k) {
      for (int dy = -shift_px; dy <= shift_px; ++dy) {
        for (int dx = -shift_px; dx <= shift_px; ++dx) {
          if (k != 0 || dx != 0 || dy != 0) out.push_back({cv::Point2d(dx, dy), 1.0 + k * scale_step});
        }
      }
    }
    return out;
  }
};

/// `region` (CV_32F) resampled as the training views would show the object if `alignment` were
/// true: out(x) = region(c + scale (x - c) + offset) about the centre c, bilinear, the border
/// replicated. The aligned alignment returns `region` itself.
inline cv::Mat aligned_region(const cv::Mat& region, const RegionAlignment& alignment) {
  if (alignment.offset_px == cv::Point2d(0.0, 0.0) && alignment.scale == 1.0) return region;
  const double cx = 0.5 * (region.cols - 1), cy = 0.5 * (region.rows - 1), s = alignment.scale;
  const cv::Matx23d warp(s, 0.0, (1.0 - s) * cx + alignment.offset_px.x, 0.0, s, (1.0 - s) * cy + alignment.offset_px.y);
  cv::Mat out;
  cv::warpAffine(region, out, warp, region.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace activesense::classify
