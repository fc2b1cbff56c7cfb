#pragma once
/// \file
/// The object's pose from the left image (section 2.2): the classifier's region is searched
/// over shifts around where the object's axis projects, coarse to fine, and the best-scoring
/// region is kept. The tracked point need not be the object's centre (the template slides over
/// the surface as the robot circles), so the best region's centre also says where the object's
/// centre is seen: its axis lies on the viewing ray through it, at the estimate's range. The
/// classifier's pose is relative to the left camera's line of sight; the grip policy wants it
/// relative to the base's heading (the head frame is not rotated against the base).

#include <cmath>

#include <opencv2/core.hpp>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/core/angles.hpp"
#include "activesense/geometry/projection.hpp"
#include "activesense/geometry/stereo_cameras.hpp"

namespace activesense::task {

/// The search's extent: +-reach_x_px horizontally, +-reach_x_px / 2 vertically, first in steps
/// of reach_x_px / 4, then around the best in steps of a quarter of that.
struct PoseSearchParameters {
  int reach_x_px = 48;

  void validate() const { core::require(reach_x_px >= 0, "reach_x_px", reach_x_px, "must not be negative"); }
};

/// The search's result.
struct PoseSearchResult {
  bool in_view = false;  ///< the axis projects into the camera (otherwise nothing was searched)
  classify::Classification classification;        ///< the best region's (its status when none was ok)
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  ///< the best region's centre, left image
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
/// frame). A result that is not ok() carries the classifier's status, unless the axis does not
/// project into the camera (in_view false).
inline PoseSearchResult search_pose(const classify::PoseClassifier& classifier, const cv::Mat& image,
                                    const geometry::CameraView<double>& camera, const Eigen::Vector3d& axis_guess,
                                    const PoseSearchParameters& parameters) {
  PoseSearchResult out;
  const auto projected = geometry::project(camera, axis_guess);
  if (!projected.ok()) return out;
  out.in_view = true;
  const cv::Size size = classifier.region_size();
  const auto classify_at = [&](const Eigen::Vector2d& centre) {
    const cv::Mat region = region_around(image, centre, size);
    return region.empty() ? classify::Classification{} : classifier.classify(region);
  };
  out.centre_px = projected.pixel;
  const auto search = [&](const Eigen::Vector2d around, int reach_x, int step) {
    for (int dy = -reach_x / 2; dy <= reach_x / 2; dy += step) {
      for (int dx = -reach_x; dx <= reach_x; dx += step) {
        const Eigen::Vector2d centre = around + Eigen::Vector2d(dx, dy);
        auto c = classify_at(centre);
        if ((c.ok() && (!out.ok() || c.best().score > out.classification.best().score)) || (!c.ok() && !out.ok())) {
          out.classification = std::move(c);
          out.centre_px = centre;
        }
      }
    }
  };
  const int coarse = std::max(1, parameters.reach_x_px / 4);
  search(projected.pixel, parameters.reach_x_px, coarse);
  if (coarse > 1) search(out.centre_px, coarse, std::max(1, coarse / 4));
  if (!out.ok()) return out;
  const Eigen::Vector3d c = camera.centre();
  out.axis = c + (axis_guess - c).norm() * camera.viewing_ray(out.centre_px);
  const double sight = std::atan2(out.axis.y() - c.y(), out.axis.x() - c.x());
  out.pose_rad = core::wrap_two_pi(out.classification.best().pose_rad + sight);
  return out;
}

}  // namespace activesense::task
