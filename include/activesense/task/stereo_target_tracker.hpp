#pragma once
/// \file
/// The paper's tracking system (section 2.1), one frame at a time: a hierarchical region tracker
/// per camera, the 9-state EKF fusing their image positions into the target's 3-D position,
/// velocity and acceleration in the head frame, with the base's motion from odometry removed
/// (estimation::apply_ego_motion) and the lenses' zoom changes passed to the trackers. Beyond
/// the paper: each tracker is predicted from the filter's projection; a tracker whose template
/// has grown or shrunk too much is re-initialised at the template size (the paper grows it from
/// 16x16 to 32x32 after zooming in), and so is one whose correlation drops (the target turns as
/// the robot circles it); when only one camera has tracked for two frames, both templates are
/// taken again at the filter's projections (recentre()); a right match found to move the tracked
/// point (confirm(), recentre()) must lie on the rows the tracked pair lies on
/// (StereoTrackerParameters::match_max_row_offset_px).

#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "activesense/estimation/consistency.hpp"
#include "activesense/estimation/constant_acceleration.hpp"
#include "activesense/estimation/stereo_measurement.hpp"
#include "activesense/geometry/projection.hpp"
#include "activesense/geometry/triangulation.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/task/target_status.hpp"
#include "activesense/vision/hierarchical_tracker.hpp"
#include "activesense/vision/stereo_match.hpp"

namespace activesense::task {

/// Parameters of the stereo target tracker. Plain value type.
struct StereoTrackerParameters {
  /// The trackers' coarse search is off here: the filter predicts the object's image position,
  /// and a poor coarse match while the robot circles the object is a new view of it, not a large
  /// motion; searching then jumps to the background (docs/tracker.md).
  StereoTrackerParameters() { tracker.coarse_search_px = 0; }

  vision::TrackerParameters tracker;
  int template_px = 32;                 ///< template size at (re-)initialisation
  double jerk_psd = 0.05;               ///< q of the white-jerk model, m^2/s^5
  double gate_probability = 0.999;      ///< chi-square gate of the updates
  double sigma_px = 1.5;                ///< the trackers' position noise, pixels
  double initial_velocity_sd = 0.3;     ///< m/s
  double initial_acceleration_sd = 0.5; ///< m/s^2
  double min_template_scale = 0.6;      ///< re-initialise the template outside [min, max]
  double max_template_scale = 1.7;
  float refresh_zncc = 0.85f;           ///< a template that matches worse is taken again (appearance change)
  int lost_after_frames = 8;            ///< frames without any update before the target is lost
  int match_reach_px = 40;              ///< recentre(): the right match is searched +-this along the rows
  double recentre_min_zncc = 0.7;       ///< recentre(): a right match must correlate at least this well
  double confirm_min_zncc = 0.5;        ///< confirm(): so must its match (the range check decides; views differ at 1 m)
  /// A right match (confirm(), recentre()) whose distance from the left pixel's epipolar line
  /// differs from the tracked pair's by more than this is no match: the calibration's errors
  /// offset every true match alike (a few rows at high zoom, followed over the frames,
  /// row_offset_px()), a match of another point by many rows. Infinity (the default: on seed 1's
  /// training session and in the whole-run test it did not yet earn its place, docs/sim.md)
  /// switches the check off; 3 px is the value measured.
  double match_max_row_offset_px = std::numeric_limits<double>::infinity();
  double row_offset_smoothing = 0.2;    ///< the tracked pair's row offset follows each stereo update by this fraction
  /// The trackers measure in the raw image; with this on, their positions are undistorted by
  /// the lens' calibration (hw::LensState::distortion) before the filter and the filter's
  /// predictions distorted back for them (ours, docs/paper_map.md "lens distortion"); off, the
  /// raw pixels go to the pinhole observation function as the paper's do. Without a calibrated
  /// distortion both are the same.
  bool undistort = true;

  void validate() const {
    tracker.validate();
    core::require(template_px >= 8, "template_px", template_px, "must be at least 8");
    core::require_positive("jerk_psd", jerk_psd);
    core::require(gate_probability > 0.0 && gate_probability < 1.0, "gate_probability", gate_probability,
                  "must be in (0, 1)");
    core::require_positive("sigma_px", sigma_px);
    core::require(min_template_scale > 0.0 && min_template_scale < 1.0 && max_template_scale > 1.0,
                  "min_template_scale", min_template_scale, "and max_template_scale must bracket 1");
    core::require(lost_after_frames >= 1, "lost_after_frames", lost_after_frames, "must be at least 1");
    core::require(match_reach_px >= 0, "match_reach_px", match_reach_px, "must not be negative");
    core::require(recentre_min_zncc > -1.0 && recentre_min_zncc <= 1.0, "recentre_min_zncc", recentre_min_zncc,
                  "must be in (-1, 1]");
    core::require(confirm_min_zncc > -1.0 && confirm_min_zncc <= 1.0, "confirm_min_zncc", confirm_min_zncc,
                  "must be in (-1, 1]");
    core::require(match_max_row_offset_px > 0.0, "match_max_row_offset_px", match_max_row_offset_px,
                  "must be positive (infinity: no check)");
    core::require(row_offset_smoothing > 0.0 && row_offset_smoothing <= 1.0, "row_offset_smoothing",
                  row_offset_smoothing, "must be in (0, 1]");
  }
};

/// What one frame gave.
struct TargetObservation {
  TargetStatus status = TargetStatus::not_initialised;
  std::array<vision::TrackResult, 2> tracks;  ///< left, right
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    ///< head frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  int frames_without_update = 0;
  int reinitialised = 0;  ///< templates re-taken or re-acquired this frame
};

/// Two trackers and the EKF. Not thread-safe; one per target.
class StereoTargetTracker {
 public:
  explicit StereoTargetTracker(StereoTrackerParameters parameters = {})
      : parameters_(parameters), model_{parameters.jerk_psd},
        trackers_{vision::HierarchicalTracker(parameters.tracker), vision::HierarchicalTracker(parameters.tracker)} {
    parameters_.validate();
  }

  bool initialised() const { return initialised_; }

  /// The size of the templates taken from now on (re-initialisation, recentre()), e.g. to keep
  /// a template on the target as the focal length or the distance changes.
  void set_template_px(int px) {
    core::require(px >= 8, "template_px", px, "must be at least 8");
    parameters_.template_px = px;
  }
  const estimation::TargetFilter<double>& filter() const { return filter_; }
  const StereoTrackerParameters& parameters() const { return parameters_; }
  const vision::HierarchicalTracker& tracker(geometry::Side side) const { return trackers_[index(side)]; }
  /// How far the tracked pair's right point lies below the left point's epipolar line at the
  /// right lens' focal length `right_fy_px` (row_offset()), smoothed over the stereo updates: the
  /// calibration's vertical mismatch. Kept as an angle, so that it follows the zoom; 0 while the row
  /// check is off (match_max_row_offset_px infinite).
  double row_offset_px(double right_fy_px) const { return row_offset_rad_ * right_fy_px; }

  /// Starts on a frame with the target's region in each image; the initial position is
  /// triangulated. Returns false (nothing changed) if either region cannot be tracked or the
  /// triangulation fails.
  bool initialise(const hw::StereoFrame& frame, const geometry::StereoHead<double>& head, const cv::Rect2d& left,
                  const cv::Rect2d& right) {
    const auto cameras = frame.cameras(head);
    std::array<vision::HierarchicalTracker, 2> trackers{vision::HierarchicalTracker(parameters_.tracker),
                                                        vision::HierarchicalTracker(parameters_.tracker)};
    if (!trackers[0].initialise(frame.left, left) || !trackers[1].initialise(frame.right, right)) return false;
    const auto l = pinhole_px(frame.left_lens, trackers[0].position());
    const auto r = pinhole_px(frame.right_lens, trackers[1].position());
    if (!l || !r) return false;
    const double sl = parameters_.sigma_px, sr = parameters_.sigma_px;
    const auto t = geometry::triangulate(cameras, *l, *r, sl, sr);
    if (!t.ok()) return false;
    Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
    x.head<3>() = t.point;
    Eigen::Matrix<double, 9, 9> p = Eigen::Matrix<double, 9, 9>::Zero();
    p.topLeftCorner<3, 3>() = t.covariance;
    p.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * std::pow(parameters_.initial_velocity_sd, 2);
    p.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() * std::pow(parameters_.initial_acceleration_sd, 2);
    filter_ = estimation::TargetFilter<double>(x, p);
    trackers_ = std::move(trackers);
    row_offset_rad_ = 0.0;
    if (row_check()) {
      row_offset_rad_ = row_offset(cameras, *l, *r).value_or(0.0) / cameras.right.intrinsics.fy;
    }
    last_ = frame;
    stamp_ = frame.stamp;
    frames_without_update_ = 0;
    initialised_ = true;
    return true;
  }

  /// A point the right image confirms (confirm()): where it is seen in each (raw) image and the
  /// triangulation of the two, head frame.
  struct ConfirmedPoint {
    Eigen::Vector2d left_px, right_px;
    Eigen::Vector3d position;
  };

  /// Whether the right image confirms that `point` (head frame) is a surface at its range: the
  /// left image's patch at its projection (the template's size) matches in the right image
  /// (confirm_min_zncc, +-match_reach_px along the rows and a few rows up and down around its
  /// right projection, on the tracked pair's rows within match_max_row_offset_px) and the
  /// two views triangulate within `range_tolerance_m` of the point's range. A point beside the
  /// object, whose patch shows the background metres behind it, is refused. Changes nothing.
  std::optional<ConfirmedPoint> confirm(const hw::StereoFrame& frame, const geometry::StereoHead<double>& head,
                                        const Eigen::Vector3d& point, double range_tolerance_m) const {
    if (!initialised_ || !point.allFinite() || !(range_tolerance_m >= 0.0)) return std::nullopt;
    const auto cameras = frame.cameras(head);
    const auto l = geometry::project(cameras.left, point), r = geometry::project(cameras.right, point);
    if (!l.ok() || !r.ok()) return std::nullopt;
    const Eigen::Vector2d left_raw = raw_px(frame.left_lens, l.pixel);
    const auto right_raw = match_in_right(frame, cameras, left_raw, raw_px(frame.right_lens, on_pair_rows(cameras, r.pixel)),
                                          parameters_.confirm_min_zncc);
    const auto right = right_raw ? pinhole_px(frame.right_lens, *right_raw) : std::nullopt;
    if (!right) return std::nullopt;
    const auto t = geometry::triangulate(cameras, l.pixel, *right, parameters_.sigma_px, parameters_.sigma_px);
    if (!t.ok() || !(std::abs(t.point.norm() - point.norm()) <= range_tolerance_m)) return std::nullopt;
    return ConfirmedPoint{left_raw, *right_raw, t.point};
  }

  /// Moves the tracked point to a confirmed one: both templates are taken again where it is
  /// seen and the filter's position is set to its triangulation (velocity, acceleration and
  /// covariance are kept). False, changing nothing, when a template there has no texture.
  bool recentre(const hw::StereoFrame& frame, const ConfirmedPoint& point) {
    if (!initialised_ || !point.position.allFinite()) return false;
    return retake(frame, point.left_px, point.right_px, point.position);
  }

  /// Moves the tracked point to `point` (head frame), e.g. back to the front of an object the
  /// robot circles: the left template is taken again at its projection, the right one where
  /// that patch matches best near the point's right projection (normalised cross-correlation on
  /// the patch scaled by the focal-length ratio, +-match_reach_px along the rows), and the
  /// filter's position is set to the triangulation of the two (velocity, acceleration and
  /// covariance are kept). A point whose depth is wrong is so corrected by the match; without a
  /// match (below recentre_min_zncc, or off the tracked pair's rows) the right template is taken
  /// at the projection moved onto the pair's rows (row_offset_px()). Returns false, changing
  /// nothing, when a projection is outside the image or without texture.
  bool recentre(const hw::StereoFrame& frame, const geometry::StereoHead<double>& head, const Eigen::Vector3d& point) {
    if (!initialised_ || !point.allFinite()) return false;
    const auto cameras = frame.cameras(head);
    const auto l = geometry::project(cameras.left, point), r = geometry::project(cameras.right, point);
    if (!l.ok() || !r.ok()) return false;
    const Eigen::Vector2d left_raw = raw_px(frame.left_lens, l.pixel);
    const Eigen::Vector2d on_rows = raw_px(frame.right_lens, on_pair_rows(cameras, r.pixel));
    const Eigen::Vector2d right_raw =
        match_in_right(frame, cameras, left_raw, on_rows, parameters_.recentre_min_zncc).value_or(on_rows);
    Eigen::Vector3d position = point;
    if (const auto right = pinhole_px(frame.right_lens, right_raw)) {
      const auto t = geometry::triangulate(cameras, l.pixel, *right, parameters_.sigma_px, parameters_.sigma_px);
      if (t.ok()) position = t.point;
    }
    return retake(frame, left_raw, right_raw, position);
  }

  /// The head moved rigidly since the last frame: a point p of the old head frame is
  /// R p + t in the new one (from odometry, for a head fixed on the base).
  bool apply_ego_motion(const Eigen::Isometry3d& new_from_old) {
    return initialised_ && estimation::apply_ego_motion(filter_, Eigen::Matrix3d(new_from_old.linear()),
                                                        Eigen::Vector3d(new_from_old.translation()));
  }

  /// The robot and the target stood still until `stamp` (a judge rating a trial, say): the
  /// filter's time moves there without a prediction across the pause, its velocity and
  /// acceleration become zero (their covariance is kept) and the trackers go on from where they
  /// were. A stamp not after the last frame's changes nothing.
  void hold_until(core::Stamp stamp) {
    if (!initialised_ || !(core::seconds_between(stamp_, stamp) > 0.0)) return;
    Eigen::Matrix<double, 9, 1> x = filter_.state();
    x.tail<6>().setZero();
    filter_.reset(x, filter_.covariance());
    stamp_ = stamp;
  }

  /// The filter predicted to `stamp` without changing it: the belief the zoom planner needs.
  /// A stamp not after the last frame's, or a prediction that is not finite, gives the belief
  /// as it is.
  estimation::TargetFilter<double> predicted(core::Stamp stamp) const {
    estimation::TargetFilter<double> f = filter_;
    const double dt = core::seconds_between(stamp_, stamp);
    if (dt > 0.0 && model_.predict(f, dt) != estimation::PredictStatus::ok) return filter_;
    return f;
  }

  /// Tracks the target into the next frame and updates the filter.
  TargetObservation update(const hw::StereoFrame& frame, const geometry::StereoHead<double>& head) {
    TargetObservation out;
    if (!initialised_) return out;
    const double dt = core::seconds_between(stamp_, frame.stamp);
    stamp_ = frame.stamp;
    if (dt > 0.0 && model_.predict(filter_, dt) != estimation::PredictStatus::ok) {
      // A belief whose prediction is not finite takes no measurement: the frame coasts.
      return coast(frame, out);
    }
    const auto cameras = frame.cameras(head);
    const std::array<const cv::Mat*, 2> images{&frame.left, &frame.right};
    const std::array<const hw::LensState*, 2> lenses{&frame.left_lens, &frame.right_lens};
    const std::array<const hw::LensState*, 2> previous{&last_.left_lens, &last_.right_lens};
    const Eigen::Vector3d predicted = filter_.state().head<3>();
    for (int i = 0; i < 2; ++i) {
      auto& tracker = trackers_[std::size_t(i)];
      const auto& k0 = previous[std::size_t(i)]->intrinsics;
      const auto& k1 = lenses[std::size_t(i)]->intrinsics;
      const double ratio = k1.fx / k0.fx;
      const auto projection = geometry::project(cameras[side(i)], predicted);
      double scale = tracker.scale();
      if (std::abs(ratio - 1.0) > 1e-9) scale *= ratio;
      if (projection.ok()) tracker.set_prediction(raw_px(*lenses[std::size_t(i)], projection.pixel), scale);
      out.tracks[std::size_t(i)] = tracker.track(*images[std::size_t(i)]);
    }
    // The update: both cameras, else each one alone. A camera whose position the gate rejects
    // while the other's is accepted has lost the target as surely as one that reports it.
    const double sl = parameters_.sigma_px, sr = parameters_.sigma_px;
    // The tracked positions in the pinhole image (a position the lens model cannot undistort is
    // not measured).
    std::array<std::optional<Eigen::Vector2d>, 2> measured;
    for (int i = 0; i < 2; ++i) {
      if (out.tracks[std::size_t(i)].status != vision::TrackStatus::tracking) continue;
      measured[std::size_t(i)] = pinhole_px(*lenses[std::size_t(i)], out.tracks[std::size_t(i)].position);
    }
    const std::array<bool, 2> tracking{measured[0].has_value(), measured[1].has_value()};
    bool updated = false;
    if (tracking[0] && tracking[1]) {
      Eigen::Vector4d z;
      z << *measured[0], *measured[1];
      updated = estimation::update_stereo(filter_, cameras, z, estimation::stereo_noise(sl, sr),
                                          estimation::chi_square_quantile(parameters_.gate_probability, 4))
                    .accepted();
      if (updated) {
        out.status = TargetStatus::stereo;
        const auto offset = row_check() ? row_offset(cameras, *measured[0], *measured[1]) : std::nullopt;
        if (offset) {
          row_offset_rad_ += parameters_.row_offset_smoothing * (*offset / cameras.right.intrinsics.fy - row_offset_rad_);
        }
      }
    }
    if (!updated) {
      std::array<bool, 2> accepted{false, false};
      for (int i = 0; i < 2 && !updated; ++i) {
        if (!tracking[std::size_t(i)]) continue;
        accepted[std::size_t(i)] =
            estimation::update_mono(filter_, cameras[side(i)], *measured[std::size_t(i)],
                                    Eigen::Matrix2d(Eigen::Matrix2d::Identity() * sl * sl),
                                    estimation::chi_square_quantile(parameters_.gate_probability, 2))
                .accepted();
        updated = accepted[std::size_t(i)];
      }
      if (updated) out.status = TargetStatus::mono;
    }
    // One camera alone does not hold the depth: after two such frames both templates are taken
    // again at the filter's projections (its error then is a few millimetres).
    frames_mono_ = out.status == TargetStatus::mono ? frames_mono_ + 1 : 0;
    if (frames_mono_ >= 2 && recentre(frame, head, Eigen::Vector3d(filter_.state().head<3>()))) {
      ++out.reinitialised;
      frames_mono_ = 0;
    }
    if (!updated) return coast(frame, out);
    frames_without_update_ = 0;
    // Templates that have grown or shrunk too far, or whose target has turned so that they match
    // worse, are taken again at the nominal size where they are (after an accepted update: the
    // position is consistent with the other camera's).
    for (int i = 0; i < 2; ++i) {
      const auto& t = out.tracks[std::size_t(i)];
      if (t.status == vision::TrackStatus::tracking &&
          (t.scale > parameters_.max_template_scale || t.scale < parameters_.min_template_scale ||
           t.zncc < parameters_.refresh_zncc)) {
        if (trackers_[std::size_t(i)].initialise(*images[std::size_t(i)], region_at(t.position))) ++out.reinitialised;
      }
    }
    return finish(frame, out);
  }

 private:
  // A frame without an update: coasting, or lost after lost_after_frames of them.
  TargetObservation coast(const hw::StereoFrame& frame, TargetObservation& out) {
    ++frames_without_update_;
    out.status = frames_without_update_ >= parameters_.lost_after_frames ? TargetStatus::lost : TargetStatus::coasting;
    return finish(frame, out);
  }

  TargetObservation finish(const hw::StereoFrame& frame, TargetObservation& out) {
    out.position = filter_.state().head<3>();
    out.covariance = filter_.covariance().topLeftCorner<3, 3>();
    out.frames_without_update = frames_without_update_;
    last_ = frame;
    return out;
  }

  // Both templates taken again at the given pixels and the filter's position set to `position`;
  // false, nothing changed, when either region cannot be tracked.
  bool retake(const hw::StereoFrame& frame, const Eigen::Vector2d& left_px, const Eigen::Vector2d& right_px,
              const Eigen::Vector3d& position) {
    std::array<vision::HierarchicalTracker, 2> trackers{vision::HierarchicalTracker(parameters_.tracker),
                                                        vision::HierarchicalTracker(parameters_.tracker)};
    if (!trackers[0].initialise(frame.left, region_at(left_px)) || !trackers[1].initialise(frame.right, region_at(right_px))) {
      return false;
    }
    trackers_ = std::move(trackers);
    Eigen::Matrix<double, 9, 1> x = filter_.state();
    x.head<3>() = position;
    filter_.reset(x, filter_.covariance());
    return true;
  }

  static int index(geometry::Side side) { return side == geometry::Side::left ? 0 : 1; }
  static geometry::Side side(int i) { return i == 0 ? geometry::Side::left : geometry::Side::right; }

  // Where the left image's patch around `left_px` is seen in the right image, searched around
  // `right_guess` (raw image pixels, as the result); none when nothing correlates to `min_zncc`
  // or the best match lies off the tracked pair's rows (match_max_row_offset_px).
  std::optional<Eigen::Vector2d> match_in_right(const hw::StereoFrame& frame, const geometry::StereoCameras<double>& cameras,
                                                const Eigen::Vector2d& left_px, const Eigen::Vector2d& right_guess,
                                                double min_zncc) const {
    const cv::Rect patch_box = cv::Rect(region_at(left_px)) & cv::Rect(0, 0, frame.left.cols, frame.left.rows);
    const double scale = frame.right_lens.intrinsics.fx / frame.left_lens.intrinsics.fx;
    if (!(scale > 0.0) || !(scale < 1e3)) return std::nullopt;
    const int reach_x = parameters_.match_reach_px, reach_y = std::max(2, reach_x / 6);
    const double width = std::round(patch_box.width * scale), height = std::round(patch_box.height * scale);
    const cv::Rect window(int(std::lround(right_guess.x() - 0.5 * width)) - reach_x,
                          int(std::lround(right_guess.y() - 0.5 * height)) - reach_y, int(width) + 2 * reach_x,
                          int(height) + 2 * reach_y);
    const auto match =
        vision::match_patch(frame.left, patch_box, scale, frame.right, window, min_zncc);
    if (!match) return std::nullopt;
    // The patch's centre relative to its box, scaled, at the best place.
    const Eigen::Vector2d right_px = Eigen::Vector2d(match->top_left.x, match->top_left.y) +
                                     scale * (left_px - Eigen::Vector2d(patch_box.x, patch_box.y));
    if (!row_check()) return right_px;
    const auto left = pinhole_px(frame.left_lens, left_px), right = pinhole_px(frame.right_lens, right_px);
    const auto offset = left && right ? row_offset(cameras, *left, *right) : std::nullopt;
    const double expected = row_offset_px(cameras.right.intrinsics.fy);
    if (!offset || !(std::abs(*offset - expected) <= parameters_.match_max_row_offset_px)) return std::nullopt;
    return right_px;
  }

  // The right pixel `right_px` moved by the tracked pair's row offset (row_offset_px()); as it
  // is without the row check.
  Eigen::Vector2d on_pair_rows(const geometry::StereoCameras<double>& cameras, const Eigen::Vector2d& right_px) const {
    if (!row_check()) return right_px;
    return right_px + Eigen::Vector2d(0.0, row_offset_px(cameras.right.intrinsics.fy));
  }

  // Whether relocations check the right match's rows (match_max_row_offset_px finite); off, the
  // pair's row offset is neither computed nor used.
  bool row_check() const { return std::isfinite(parameters_.match_max_row_offset_px); }

  // How far `right_px` lies below the epipolar line of `left_px` in the right image (the line
  // through the right projections of the left ray's points at 0.8 and 1.25 times the depth the
  // pair triangulates to), in right pixels, positive downwards. None when the pair does not
  // triangulate or the line does not project.
  static std::optional<double> row_offset(const geometry::StereoCameras<double>& cameras, const Eigen::Vector2d& left_px,
                                          const Eigen::Vector2d& right_px) {
    const auto t = geometry::triangulate(cameras, left_px, right_px);
    if (!t.ok()) return std::nullopt;
    const Eigen::Vector3d c = cameras.left.centre(), ray = cameras.left.viewing_ray(left_px);
    const double depth = (t.point - c).dot(ray);
    const auto near = geometry::project(cameras.right, Eigen::Vector3d(c + 0.8 * depth * ray));
    const auto far = geometry::project(cameras.right, Eigen::Vector3d(c + 1.25 * depth * ray));
    if (!near.ok() || !far.ok() || !((far.pixel - near.pixel).norm() > 1e-9)) return std::nullopt;
    const Eigen::Vector2d along = (far.pixel - near.pixel).normalized();
    Eigen::Vector2d normal(-along.y(), along.x());
    if (normal.y() < 0.0) normal = -normal;
    return (right_px - near.pixel).dot(normal);
  }

  // A raw-image pixel of the lens' camera in the pinhole image the filter and the geometry see
  // (the lens' distortion removed), and back; the identity with `undistort` off or a lens
  // without distortion. Empty where the lens model cannot undistort it.
  std::optional<Eigen::Vector2d> pinhole_px(const hw::LensState& lens, const Eigen::Vector2d& raw) const {
    if (!parameters_.undistort) return raw;
    return lens.distortion.undistort_pixel(lens.intrinsics, raw);
  }
  Eigen::Vector2d raw_px(const hw::LensState& lens, const Eigen::Vector2d& pinhole) const {
    if (!parameters_.undistort) return pinhole;
    return lens.distortion.distort_pixel(lens.intrinsics, pinhole);
  }

  cv::Rect2d region_at(const Eigen::Vector2d& centre) const {
    const double s = parameters_.template_px;
    return {centre.x() - 0.5 * (s - 1.0), centre.y() - 0.5 * (s - 1.0), s, s};
  }

  StereoTrackerParameters parameters_;
  estimation::ConstantAccelerationModel<double> model_;
  std::array<vision::HierarchicalTracker, 2> trackers_;
  estimation::TargetFilter<double> filter_{Eigen::Matrix<double, 9, 1>::Zero(), Eigen::Matrix<double, 9, 9>::Identity()};
  hw::StereoFrame last_;
  core::Stamp stamp_;
  double row_offset_rad_ = 0.0;  // the tracked pair's row offset over the right lens' fy
  int frames_without_update_ = 0, frames_mono_ = 0;
  bool initialised_ = false;
};

}  // namespace activesense::task
