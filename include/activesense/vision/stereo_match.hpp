#pragma once
/// \file
/// Finding a region of one camera's image in the other camera's (the right template of a stereo
/// target at selection and at re-centring, section 2.1): normalised cross-correlation
/// (cv::TM_CCOEFF_NORMED) of the patch, scaled by the focal lengths' ratio, over a search window.

#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

namespace activesense::vision {

/// Where a patch was found: the top-left corner of the (scaled) patch in the other image, and
/// its correlation.
struct PatchMatch {
  cv::Point2d top_left;
  double zncc = 0.0;
};

/// The best match of `source(patch_box)`, resized by `scale` (the other camera's focal length
/// over the source camera's), within `window` of `target`; none when the images are empty or of
/// different types, the patch (clipped to the source, then scaled) is smaller than
/// `min_patch_px` on a side or does not fit into the window (clipped to the target), `scale` is
/// not finite and positive, or no place correlates to `min_zncc`. A point p of the source patch
/// is seen at top_left + scale * (p - patch_box's clipped top-left).
inline std::optional<PatchMatch> match_patch(const cv::Mat& source, const cv::Rect& patch_box, double scale,
                                             const cv::Mat& target, const cv::Rect& window, double min_zncc,
                                             int min_patch_px = 8) {
  if (source.empty() || target.empty() || source.type() != target.type() || !(scale > 0.0) || !std::isfinite(scale)) {
    return std::nullopt;
  }
  const cv::Rect box = patch_box & cv::Rect(0, 0, source.cols, source.rows);
  if (box.width < min_patch_px || box.height < min_patch_px) return std::nullopt;
  cv::Mat patch = source(box);
  if (scale != 1.0) cv::resize(source(box), patch, cv::Size(), scale, scale, cv::INTER_AREA);
  if (patch.cols < min_patch_px || patch.rows < min_patch_px) return std::nullopt;
  const cv::Rect search = window & cv::Rect(0, 0, target.cols, target.rows);
  if (search.width < patch.cols || search.height < patch.rows) return std::nullopt;
  cv::Mat score;
  cv::matchTemplate(target(search), patch, score, cv::TM_CCOEFF_NORMED);
  double best = 0.0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  if (!(best >= min_zncc)) return std::nullopt;
  return PatchMatch{cv::Point2d(search.x + at.x, search.y + at.y), best};
}

}  // namespace activesense::vision
