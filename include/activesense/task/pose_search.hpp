#pragma once
/// \file
/// The object's pose from the left image (section 2.2): the classifier's region is searched
/// over shifts around where the object's axis projects, coarse to fine, and the best-scoring
/// region is kept. The tracked point need not be the object's centre (the template slides over
/// the surface as the robot circles), so the best region's centre also says where the object's
/// centre is seen: its axis lies on the viewing ray through it, at the estimate's range. The
/// classifier's pose is relative to the left camera's line of sight; the grip policy wants it
/// relative to the base's heading (the head frame is not rotated against the base). A check
/// may refuse candidate regions (the task refuses those the right image does not confirm on the
/// object, ours): the best accepted region is kept. A classifier that searches the region's
/// small misalignments (region_alignment.hpp) says where in the region the object lies; the
/// object's centre is taken there.

#include <cmath>
#include <functional>

#include <opencv2/core.hpp>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/core/angles.hpp"
#include "activesense/geometry/projection.hpp"
#include "activesense/geometry/stereo_cameras.hpp"

namespace activesense::task {

/// The search's extent: +-reach_x_px horizontally and +-reach_y_px vertically, first in steps of
/// reach_x_px / 4, then around the best over one such step (+-half of it vertically) in steps of
/// fine_step_px (at most the first step). A classifier that searches small misalignments itself
/// covers what lies between the fine steps: the wavelet classifier's +-2 px (region_alignment.hpp)
/// with steps of 5 px; 3 px without it (a quarter of the first step, as before that search).
struct PoseSearchParameters {
  int reach_x_px = 48;
  int reach_y_px = 24;
  int fine_step_px = 5;

  void validate() const {
    core::require(reach_x_px >= 0, "reach_x_px", reach_x_px, "must not be negative");
    core::require(reach_y_px >= 0, "reach_y_px", reach_y_px, "must not be negative");
    core::require(fine_step_px >= 1, "fine_step_px", fine_step_px, "must be at least 1");
  }
};

/// Decides whether a candidate region shows the object, from the axis point seen at its centre
/// (head frame): true accepts it.
using PoseCandidateCheck = std::function<bool(const Eigen::Vector3d& axis)>;

/// The search's result.
struct PoseSearchResult {
  bool in_view = false;  ///< the axis projects into the camera (otherwise nothing was searched)
  bool accepted = false; ///< the region passed the check (without a check: every ok region); false also when none is ok
  classify::Classification classification;        ///< the best region's (its status when none was ok)
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  ///< the object's centre in the best region (its alignment), left image
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();       ///< the object's axis point seen there, head frame
  double pose_rad = std::numeric_limits<double>::quiet_NaN();  ///< the best pose, relative to the base's heading, [0, 2 pi)

  bool ok() const { return classification.ok(); }
};

/// The classifier's region of `image` centred on `centre_px` (replicated at the image border).
inline cv::Mat region_around(const cv::Mat& image, const Eigen::Vector2d& centre_px, cv::Size size) {
  const cv::Rect box(int(std::lround(centre_px.x() - 0.5 * (size.width - 1))),
                     int(std::lround(centre_px.y() - 0.5 * (size.height - 1))), size.width, size.height);
  const cv::Rect inside = box & cv::Rect(0, 0, image.cols, image.rows);
  if (inside.area() == 0) return {};
  cv::Mat region;
  cv::copyMakeBorder(image(inside), region, inside.y - box.y, box.y + box.height - inside.y - inside.height,
                     inside.x - box.x, box.x + box.width - inside.x - inside.width, cv::BORDER_REPLICATE);
  return region;
}

/// Searches the object's pose in the left image around the projection of `axis_guess` (head
/// frame): the best-scoring region that `check` accepts (every region without a check), or the
/// best refused one when none is accepted (`accepted` false). The check is called only for a
/// region that scores better than the best accepted so far. A result that is not ok() carries the
/// classifier's status, unless the axis does not project into the camera (in_view false).
inline PoseSearchResult search_pose(const classify::PoseClassifier& classifier, const cv::Mat& image,
                                    const geometry::CameraView<double>& camera, const Eigen::Vector3d& axis_guess,
                                    const PoseSearchParameters& parameters, const PoseCandidateCheck& check = {}) {
  PoseSearchResult out;
  const auto projected = geometry::project(camera, axis_guess);
  if (!projected.ok()) return out;
  out.in_view = true;
  const cv::Size size = classifier.region_size();
  const Eigen::Vector3d c = camera.centre();
  const double range = (axis_guess - c).norm();
  const auto axis_at = [&](const Eigen::Vector2d& centre) -> Eigen::Vector3d {
    return c + range * camera.viewing_ray(centre);
  };
  // The best region of all and the best accepted one.
  struct Best {
    classify::Classification classification;
    Eigen::Vector2d centre_px;
    bool ok() const { return classification.ok(); }
  };
  Best any{{}, projected.pixel}, accepted{{}, projected.pixel};
  const auto better = [](const classify::Classification& a, const Best& b) {
    return a.ok() && (!b.ok() || a.best().score > b.classification.best().score);
  };
  // The offsets k step within +-reach, about `around`.
  const auto search = [&](const Eigen::Vector2d around, int reach_x, int reach_y, int step) {
    for (int dy = -(reach_y / step) * step; dy <= reach_y; dy += step) {
      for (int dx = -(reach_x / step) * step; dx <= reach_x; dx += step) {
        const Eigen::Vector2d centre = around + Eigen::Vector2d(dx, dy);
        const cv::Mat region = region_around(image, centre, size);
        auto found = region.empty() ? classify::Classification{} : classifier.classify(region);
        if (!found.ok() && !any.ok()) any = {found, centre};  // no region ok yet: keep a status
        if (better(found, accepted) && (!check || check(axis_at(centre)))) accepted = {found, centre};
        if (better(found, any)) any = {std::move(found), centre};
      }
    }
  };
  const int coarse = std::max(1, parameters.reach_x_px / 4);
  search(projected.pixel, parameters.reach_x_px, parameters.reach_y_px, coarse);
  if (coarse > 1) {
    search(accepted.ok() ? accepted.centre_px : any.centre_px, coarse, coarse / 2,
           std::min(coarse, parameters.fine_step_px));
  }
  const Best& best = accepted.ok() ? accepted : any;
  out.accepted = accepted.ok();
  out.classification = best.classification;
  out.centre_px = best.centre_px;
  if (!out.ok()) return out;
  const cv::Point2d offset = out.classification.best().alignment.offset_px;
  out.centre_px += Eigen::Vector2d(offset.x, offset.y);
  out.axis = axis_at(out.centre_px);
  const double sight = std::atan2(out.axis.y() - c.y(), out.axis.x() - c.x());
  out.pose_rad = core::wrap_two_pi(out.classification.best().pose_rad + sight);
  return out;
}

}  // namespace activesense::task
