#pragma once
/// \file
/// The hierarchical region tracker of the paper (section 2.1, Fig. 3; Zobel et al., 2002): k
/// levels, each half the resolution of the one below. The previous estimate enters at the
/// coarsest level with its translation divided by 2^(k-1), is refined there, and is passed down
/// (translation times 2 per level; the scale is resolution independent), the finest level
/// giving the new estimate. Motions about 2^(k-1) times larger than a single level handles are
/// followed at the accuracy of level 0.
///
/// The templates of every level come from the reference frame's pyramid, built with the same
/// filter as at run time (RoiPyramid), and the run-time pyramid covers only the predicted
/// region plus a search margin, in buffers allocated at initialisation: tracking a frame
/// allocates nothing. Loss is a status, never an exception.

#include <array>
#include <cmath>
#include <string_view>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "activesense/core/check.hpp"
#include "activesense/vision/region_tracker.hpp"
#include "activesense/vision/roi_pyramid.hpp"

namespace activesense::vision {

/// Tracker settings. Plain value type with documented defaults.
struct TrackerParameters {
  int levels = 3;                   ///< k of the paper
  RegionTrackerParameters region;   ///< per-level iteration control
  int search_margin_px = 24;        ///< level-0 pixels around the predicted region in the pyramid
  float min_zncc = 0.75f;           ///< below it the target is lost (low correlation)
  float min_scale = 0.2f;           ///< relative to the template; outside [min, max] the target is lost
  float max_scale = 5.0f;
  float max_scale_capacity = 2.0f;  ///< the pyramid buffers hold regions up to this scale without reallocating
  int min_scale_template_px = 16;   ///< levels whose template is smaller estimate translation only
  int coarse_search_px = 4;         ///< whole-pixel search radius on the coarsest level (0: none), run
                                    ///< when its iterations end below coarse_search_below_zncc (not
                                    ///< with robust weighting)
  float coarse_search_below_zncc = 0.9f;

  void validate() const {
    core::require(levels >= 1 && levels <= 6, "levels", levels, "must lie in [1, 6]");
    region.validate();
    core::require(search_margin_px >= 0, "search_margin_px", search_margin_px, "must not be negative");
    core::require(coarse_search_px >= 0 && coarse_search_px <= 8, "coarse_search_px", coarse_search_px,
                  "must lie in [0, 8]");
    core::require_in_range("min_zncc", min_zncc, -1.0f, 1.0f);
    core::require(min_scale > 0.0f && min_scale < max_scale, "min_scale", min_scale, "must lie in (0, max_scale)");
    core::require(max_scale_capacity >= 1.0f, "max_scale_capacity", max_scale_capacity, "must be at least 1");
  }
};

/// The state of the target after a frame.
enum class TrackStatus {
  tracking,
  lost_out_of_image,      ///< the region left the image
  lost_scale,             ///< the scale left [min_scale, max_scale]
  lost_low_correlation,   ///< the final ZNCC fell below min_zncc (occlusion, appearance change)
  lost_diverged,          ///< the iterations produced non-finite or degenerate motion
  not_initialised,        ///< no template yet (or the last initialisation failed)
  invalid_image,          ///< empty image, wrong type
};

constexpr std::string_view to_string(TrackStatus status) {
  switch (status) {
    case TrackStatus::tracking: return "tracking";
    case TrackStatus::lost_out_of_image: return "lost: out of image";
    case TrackStatus::lost_scale: return "lost: scale out of bounds";
    case TrackStatus::lost_low_correlation: return "lost: low correlation";
    case TrackStatus::lost_diverged: return "lost: diverged";
    case TrackStatus::not_initialised: return "not initialised";
    case TrackStatus::invalid_image: return "invalid image";
  }
  return "unknown";
}

/// One frame's result: the region's centre (level-0 image pixels) and scale, the status, the
/// final ZNCC, iterations per level (index 0 = finest), and the robust inlier ratio.
struct TrackResult {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double scale = 1.0;
  TrackStatus status = TrackStatus::not_initialised;
  float zncc = 0.0f;
  std::array<int, 6> iterations{};
  float inlier_ratio = 1.0f;

  bool tracking() const { return status == TrackStatus::tracking; }
};

/// The k-level tracker. Not safe for concurrent use; one per camera.
class HierarchicalTracker {
 public:
  explicit HierarchicalTracker(TrackerParameters parameters = {}) : parameters_(parameters) { parameters_.validate(); }

  const TrackerParameters& parameters() const { return parameters_; }

  /// Takes the template from `region` (x, y, w, h in level-0 pixels; the centre is x + (w-1)/2,
  /// y + (h-1)/2 in the pixel-centre convention) of `frame` (CV_8UC1 or CV_32FC1). The size is
  /// rounded to a multiple of 2^(k-1), at least 2 samples on the coarsest level. Allocates every
  /// buffer the tracking needs. Returns false, leaving the tracker uninitialised, for an empty
  /// or wrong-type image, a region not inside the image, or one without texture.
  bool initialise(const cv::Mat& frame, const cv::Rect2d& region) {
    initialised_ = false;
    if (!valid_image(frame) || !(region.width >= 2 && region.height >= 2) || region.x < 0 || region.y < 0 ||
        region.x + region.width > frame.cols || region.y + region.height > frame.rows) {
      return false;
    }
    const int k = parameters_.levels, block = 1 << (k - 1);
    const auto rounded = [&](double v) { return std::max(2 * block, int(std::lround(v / block)) * block); };
    width_ = rounded(region.width);
    height_ = rounded(region.height);
    centre_ = {region.x + (region.width - 1.0) / 2.0, region.y + (region.height - 1.0) / 2.0};
    scale_ = 1.0;
    // Buffers: the region at up to max_scale_capacity, the search margin, the filter's reach.
    const int reach = 4 * block, extra = 2 * (parameters_.search_margin_px + reach) + (1 << k);
    const cv::Size capacity(int(std::ceil(width_ * parameters_.max_scale_capacity)) + extra,
                            int(std::ceil(height_ * parameters_.max_scale_capacity)) + extra);
    pyramid_.configure(k, capacity);
    for (int l = 0; l < k; ++l) templates_[std::size_t(l)].configure(width_ >> l, height_ >> l);
    if (!build_pyramid(frame, 1.0)) return false;
    for (int l = 0; l < k; ++l) {
      const double f = 1.0 / double(1 << l);
      if (!templates_[std::size_t(l)].build(pyramid_.level(l), pyramid_.origin(l), float(centre_.x() * f),
                                            float(centre_.y() * f), parameters_.region.gain_bias)) {
        return false;
      }
    }
    initialised_ = true;
    return true;
  }

  bool initialised() const { return initialised_; }
  int template_width() const { return width_; }
  int template_height() const { return height_; }
  const Eigen::Vector2d& position() const { return centre_; }
  double scale() const { return scale_; }

  /// Overrides the prediction for the next frame (e.g. from the filter's estimate).
  void set_prediction(const Eigen::Vector2d& position, double scale) {
    if (position.allFinite() && std::isfinite(scale) && scale > 0.0) {
      centre_ = position;
      scale_ = scale;
    }
  }

  /// The lens changed its focal length by `ratio` (new / old) between frames and its principal
  /// point from `principal_before` to `principal_after`: the image of a static scene point moves
  /// to c' + ratio (p - c) and the region grows by `ratio`. Predicts that before the next frame.
  void notify_zoom(double ratio, const Eigen::Vector2d& principal_before, const Eigen::Vector2d& principal_after) {
    if (!(ratio > 0.0) || !std::isfinite(ratio) || !principal_before.allFinite() || !principal_after.allFinite()) return;
    centre_ = principal_after + ratio * (centre_ - principal_before);
    scale_ *= ratio;
  }

  /// Tracks the region into `frame`, coarse to fine from the current prediction.
  TrackResult track(const cv::Mat& frame) {
    TrackResult result;
    result.position = centre_;
    result.scale = scale_;
    if (!initialised_) return result;
    if (!valid_image(frame)) {
      result.status = TrackStatus::invalid_image;
      return result;
    }
    if (!build_pyramid(frame, scale_)) {
      result.status = scale_ > parameters_.max_scale_capacity ? TrackStatus::lost_scale : TrackStatus::lost_out_of_image;
      return result;
    }
    const int k = parameters_.levels;
    float ux = float(centre_.x() / double(1 << (k - 1))), uy = float(centre_.y() / double(1 << (k - 1)));
    float s = float(scale_);
    bool inside = true;
    for (int l = k - 1; l >= 0; --l) {
      auto& t = templates_[std::size_t(l)];
      const bool translation_only = l > 0 && std::min(t.width(), t.height()) < parameters_.min_scale_template_px;
      LevelResult r =
          t.track(pyramid_.level(l), pyramid_.origin(l), ux, uy, s, parameters_.region, translation_only, l > 0);
      if (l == k - 1 && parameters_.coarse_search_px > 0 && r.finite && parameters_.region.robust == RobustLoss::none) {
        // A motion beyond the iterations' reach leaves a poor match on the coarsest level: search
        // around the prediction, iterate again from the best offset, keep the better match. Not
        // with robust weighting: there a poor match is the expected occlusion, and the search's
        // unweighted ZNCC would follow the occluder.
        const float matched = t.zncc(pyramid_.level(l), pyramid_.origin(l), r.ux, r.uy, r.scale);
        if (!(matched >= parameters_.coarse_search_below_zncc)) {
          float sx = ux, sy = uy;
          t.search(pyramid_.level(l), pyramid_.origin(l), sx, sy, s, parameters_.coarse_search_px);
          LevelResult searched =
              t.track(pyramid_.level(l), pyramid_.origin(l), sx, sy, s, parameters_.region, translation_only, true);
          if (searched.finite &&
              t.zncc(pyramid_.level(l), pyramid_.origin(l), searched.ux, searched.uy, searched.scale) > matched) {
            searched.iterations += r.iterations;
            r = searched;
          }
        }
      }
      result.iterations[std::size_t(l)] = r.iterations;
      if (!r.finite) {
        result.status = TrackStatus::lost_diverged;
        return result;
      }
      ux = r.ux;
      uy = r.uy;
      s = r.scale;
      inside = r.inside;
      result.inlier_ratio = r.inlier_ratio;
      if (l > 0) {
        ux *= 2.0f;
        uy *= 2.0f;
      }
    }
    result.position = {double(ux), double(uy)};
    result.scale = double(s);
    result.zncc = templates_[0].zncc(pyramid_.level(0), pyramid_.origin(0), ux, uy, s);
    const double half_w = 0.5 * s * width_, half_h = 0.5 * s * height_;
    if (!(s >= parameters_.min_scale && s <= parameters_.max_scale)) {
      result.status = TrackStatus::lost_scale;
    } else if (ux - half_w < -0.5 || uy - half_h < -0.5 || ux + half_w > frame.cols - 0.5 || uy + half_h > frame.rows - 0.5) {
      result.status = TrackStatus::lost_out_of_image;
    } else if (!inside) {
      result.status = TrackStatus::lost_diverged;  // ran beyond the search margin
    } else if (!(result.zncc >= parameters_.min_zncc)) {
      result.status = TrackStatus::lost_low_correlation;
    } else {
      result.status = TrackStatus::tracking;
      centre_ = result.position;
      scale_ = result.scale;
    }
    return result;
  }

 private:
  static bool valid_image(const cv::Mat& frame) {
    return !frame.empty() && frame.channels() == 1 && (frame.depth() == CV_8U || frame.depth() == CV_32F) &&
           frame.cols >= 4 && frame.rows >= 4;
  }

  // The pyramid around the region predicted at centre_ with scale `scale`.
  bool build_pyramid(const cv::Mat& frame, double scale) {
    if (!(scale > 0.0) || scale > parameters_.max_scale_capacity || !centre_.allFinite()) return false;
    const int reach = 4 * (1 << (parameters_.levels - 1));
    const int margin = parameters_.search_margin_px + reach;
    const int w = int(std::ceil(width_ * scale)) + 2 * margin, h = int(std::ceil(height_ * scale)) + 2 * margin;
    const cv::Point top_left(int(std::floor(centre_.x() - w / 2.0)), int(std::floor(centre_.y() - h / 2.0)));
    // A region entirely outside the image is lost.
    if (top_left.x + w < 0 || top_left.y + h < 0 || top_left.x >= frame.cols || top_left.y >= frame.rows) return false;
    return pyramid_.build(frame, top_left, cv::Size(w + (1 << parameters_.levels), h + (1 << parameters_.levels)));
  }

  TrackerParameters parameters_;
  RoiPyramid pyramid_;
  std::array<LevelTemplate, 6> templates_;
  int width_ = 0, height_ = 0;
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();
  double scale_ = 1.0;
  bool initialised_ = false;
};

}  // namespace activesense::vision
