#pragma once
/// \file
/// The zoom planner of section 2.1 and 2.3: the pair of lens motor positions (the action a) that
/// maximises the expected information gain of the next observation, weighted by the visibility
/// of the target (eq. (4)-(5)) and by the classifier weight (eq. (16)), over the two lens
/// ranges: a grid of candidates (size configurable), then a pattern search from the best one.
///
/// Options beyond the paper: only candidates the lenses can reach before the next frame (the
/// input's `left_reach` / `right_reach`, from the lens speed and the frame period, and at most
/// `max_position_step`), a largest focal length per lens (the input's `max_left_focal_px` /
/// `max_right_focal_px`: the task's template-texture limit), one shared zoom for both cameras,
/// four visibility cases instead of two, and two safety margins that keep the planner from
/// zooming in too far when the head or the lenses lag: visibility computed from the covariance
/// inflated by k^2 (`covariance_inflation`) and a floor on the visibility w1
/// (`min_visibility`). The tracker's template margin scales with the zoom: a half size of h
/// pixels at the current focal length f0 is h f / f0 at f.
///
/// Eq. (16) when the classifier's preferred level is beyond the left lens's reach this frame: the
/// preferred level is the left lens's only candidate, so that the lens, commanded there, moves
/// toward it at full speed (the paper's w_c, 1000 outside a fixed tolerance of the preferred
/// level, would weight every reachable candidate alike and leave the lens where eq. (5) puts
/// it). Likewise a lens above its largest allowed focal length is sent straight to it. Each
/// decision says which constraint decided it (ZoomBound).
///
/// Per decision the geometry is linearised once (the normalised image coordinates and their
/// Jacobians for both cameras, and the 2x2 blocks J P J^T); a candidate then only rescales them
/// by its focal lengths: S = D (J P J^T) D + R(a), D = diag(fxL, fyL, fxR, fyR).

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "activesense/core/check.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/zoom/criterion.hpp"
#include "activesense/zoom/visibility.hpp"
#include "activesense/zoom/zoom_bound.hpp"

namespace activesense::zoom {

/// Planner settings. Plain value type with documented defaults.
template <typename Scalar>
struct ZoomPlannerParameters {
  int grid_size = 32;                 ///< candidates per lens (grid_size^2 pairs; grid_size with shared_zoom)
  int refine_iterations = 12;         ///< pattern-search steps after the grid (0: grid only)
  bool shared_zoom = false;           ///< one motor position for both lenses
  Scalar max_position_step = std::numeric_limits<Scalar>::infinity();  ///< reachable per decision, motor units
  VisibilityCases cases = VisibilityCases::paper;
  Scalar covariance_inflation = Scalar(1);  ///< k >= 1: visibility of N(h, k^2 H P H^T + R)
  Scalar min_visibility = Scalar(0);        ///< w1 floor for a candidate to be chosen
  Scalar template_half_size_px = Scalar(8); ///< tracker template half size at the current zoom
  Scalar coupling_limit = Scalar(0.05);     ///< above it, visibility falls back to Monte Carlo
  int monte_carlo_samples = 4000;           ///< common random numbers for that fallback
  std::uint64_t seed = 1;                   ///< for those samples

  void validate() const {
    core::require(grid_size >= 2, "grid_size", grid_size, "must be at least 2");
    core::require(refine_iterations >= 0, "refine_iterations", refine_iterations, "must not be negative");
    core::require(max_position_step > Scalar(0), "max_position_step", max_position_step, "must be positive");
    core::require(covariance_inflation >= Scalar(1) && std::isfinite(covariance_inflation), "covariance_inflation",
                  covariance_inflation, "must be finite and >= 1");
    core::require_in_range("min_visibility", min_visibility, Scalar(0), Scalar(1));
    core::require_non_negative("template_half_size_px", template_half_size_px);
  }
};

/// What the planner needs per decision: the predicted belief's position part (head frame), the
/// head's joint angles and the lenses' motor positions now, how far each lens gets before the
/// next frame, the largest focal lengths allowed, and the classifier's request.
template <typename Scalar>
struct ZoomPlanningInput {
  Eigen::Matrix<Scalar, 3, 1> position;
  Eigen::Matrix<Scalar, 3, 3> position_covariance;
  geometry::HeadJointState<Scalar> joints;
  Scalar left_position = Scalar(0);
  Scalar right_position = Scalar(0);
  Scalar left_reach = std::numeric_limits<Scalar>::infinity();   ///< motor units before the next frame
  Scalar right_reach = std::numeric_limits<Scalar>::infinity();
  Scalar max_left_focal_px = std::numeric_limits<Scalar>::infinity();   ///< no candidate beyond (ours)
  Scalar max_right_focal_px = std::numeric_limits<Scalar>::infinity();
  ClassifierWeight<Scalar> classifier;
};

/// The outcome of a decision.
enum class ZoomStatus {
  ok,
  below_visibility_floor,  ///< no candidate reached min_visibility; the most visible one is returned
  invalid_input,           ///< non-finite input or a covariance that is not positive definite
  behind_cameras,          ///< the predicted position is not in front of both cameras
};

/// One evaluated action.
template <typename Scalar>
struct ZoomEvaluation {
  Scalar left_position = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar right_position = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar expected_gain = std::numeric_limits<Scalar>::quiet_NaN();  ///< E[g] = log|P-| - E[log|P+|]
  Scalar score = -std::numeric_limits<Scalar>::infinity();          ///< E[g] / w_c
  CaseGains<Scalar> gains;
  Visibility<Scalar> visibility;
};

/// The chosen action.
template <typename Scalar>
struct ZoomDecision : ZoomEvaluation<Scalar> {
  ZoomStatus status = ZoomStatus::invalid_input;
  ZoomBound bound = ZoomBound::none;
  bool ok() const { return status == ZoomStatus::ok || status == ZoomStatus::below_visibility_floor; }
};

/// The zoom planner. Immutable after construction; plan() is safe to call from several threads.
template <typename Scalar>
class ZoomPlanner {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  using Mat4 = Eigen::Matrix<Scalar, 4, 4>;

  ZoomPlanner(geometry::StereoHead<Scalar> head, geometry::ZoomLensModel<Scalar> left_lens,
              geometry::ZoomLensModel<Scalar> right_lens, ZoomPlannerParameters<Scalar> parameters = {})
      : head_(std::move(head)), lens_{std::move(left_lens), std::move(right_lens)}, parameters_(parameters),
        estimator_(make_estimator(parameters)) {
    parameters_.validate();
  }

  const ZoomPlannerParameters<Scalar>& parameters() const { return parameters_; }
  const geometry::ZoomLensModel<Scalar>& lens(geometry::Side side) const { return lens_[index(side)]; }

  /// The best action for the next frame.
  ZoomDecision<Scalar> plan(const ZoomPlanningInput<Scalar>& input) const {
    ZoomDecision<Scalar> decision;
    Linearisation lin;
    decision.status = linearise(input, lin);
    if (decision.status != ZoomStatus::ok) return decision;

    // Per lens: the reachable positions, then no focal length above the largest allowed. A lens
    // above it even at the lower end of its reach gets the largest allowed position as its only
    // candidate: commanded there directly it comes down at full speed (a goal within the reach,
    // planned anew each frame from a lens that answers with a latency, would move it at a
    // fraction of its speed).
    const Scalar reach[2] = {std::fmin(parameters_.max_position_step, input.left_reach),
                             std::fmin(parameters_.max_position_step, input.right_reach)};
    const Scalar max_focal[2] = {input.max_left_focal_px, input.max_right_focal_px};
    Scalar reach_edge[2][2], texture_edge[2];
    const auto range = [&](int side, Scalar current) {
      const auto& lens = lens_[side];
      const Scalar now = lens.clamp_position(current);
      std::pair<Scalar, Scalar> r{std::fmax(lens.min_position(), now - reach[side]),
                                  std::fmin(lens.max_position(), now + reach[side])};
      reach_edge[side][0] = r.first > lens.min_position() ? r.first : -std::numeric_limits<Scalar>::infinity();
      reach_edge[side][1] = r.second < lens.max_position() ? r.second : std::numeric_limits<Scalar>::infinity();
      texture_edge[side] = std::numeric_limits<Scalar>::infinity();
      if (max_focal[side] < lens.intrinsics(r.second).fx) {
        const Scalar top = max_focal[side] > lens.min_focal_px() ? lens.focal_to_position(max_focal[side])
                                                                 : lens.min_position();
        r = top >= r.first ? std::pair<Scalar, Scalar>{r.first, top} : std::pair<Scalar, Scalar>{top, top};
        texture_edge[side] = top;
      }
      return r;
    };
    auto left_range = range(0, input.left_position);
    auto right_range = range(1, input.right_position);
    if (parameters_.shared_zoom) {
      left_range = right_range = {std::fmax(left_range.first, right_range.first),
                                  std::fmin(left_range.second, right_range.second)};
      if (left_range.first > left_range.second) left_range = right_range = range(0, input.left_position);
    }
    // Eq. (16) with the classifier's level out of the left lens's reach: that level is the left
    // lens's only candidate (commanded there directly, it moves at full speed; as above).
    const ClassifierWeight<Scalar>& classifier = input.classifier;
    const bool classifier_out_of_reach =
        classifier.pending && (classifier.preferred_left_position < left_range.first - classifier.tolerance ||
                               classifier.preferred_left_position > left_range.second + classifier.tolerance);
    if (classifier_out_of_reach) {
      const Scalar p = lens_[0].clamp_position(classifier.preferred_left_position);
      left_range = {p, p};
    }
    std::vector<Scalar> left_candidates = grid(left_range);
    const std::vector<Scalar> right_candidates = grid(right_range);
    if (classifier.pending) {
      // The preferred level and the edges of its tolerance band are always candidates.
      const auto& c = classifier;
      for (Scalar p : {c.preferred_left_position - c.tolerance, c.preferred_left_position,
                       c.preferred_left_position + c.tolerance}) {
        if (p >= left_range.first && p <= left_range.second) left_candidates.push_back(p);
      }
    }

    // The lens state of each grid candidate, evaluated once per lens, not once per pair.
    std::vector<LensState> left_states, right_states;
    for (Scalar p : left_candidates) left_states.push_back(lens_state(0, p));
    for (Scalar p : right_candidates) right_states.push_back(lens_state(1, p));

    ZoomEvaluation<Scalar> best, most_visible;
    // For ZoomBound: the best candidate without the visibility floor, and without w_c.
    std::pair<Scalar, Scalar> without_floor, without_classifier;
    Scalar without_floor_score = -std::numeric_limits<Scalar>::infinity();
    Scalar without_classifier_gain = -std::numeric_limits<Scalar>::infinity();
    const auto consider_states = [&](const LensState& l, const LensState& r) {
      const ZoomEvaluation<Scalar> e = evaluate(lin, classifier, l, r);
      if (!e.visibility.ok()) return;
      if (!(most_visible.visibility.both >= e.visibility.both)) most_visible = e;
      if (e.score > without_floor_score) {
        without_floor_score = e.score;
        without_floor = {e.left_position, e.right_position};
      }
      if (!(e.visibility.both >= parameters_.min_visibility)) return;
      if (e.score > best.score) best = e;
      if (e.expected_gain > without_classifier_gain) {
        without_classifier_gain = e.expected_gain;
        without_classifier = {e.left_position, e.right_position};
      }
    };
    const auto consider = [&](Scalar pl, Scalar pr) { consider_states(lens_state(0, pl), lens_state(1, pr)); };
    if (parameters_.shared_zoom) {
      for (std::size_t i = 0; i < left_states.size(); ++i) consider_states(left_states[i], lens_state(1, left_candidates[i]));
    } else {
      for (const auto& l : left_states)
        for (const auto& r : right_states) consider_states(l, r);
    }
    if (!std::isfinite(best.score)) {
      static_cast<ZoomEvaluation<Scalar>&>(decision) = most_visible;
      decision.status = ZoomStatus::below_visibility_floor;
      decision.bound = ZoomBound::visibility;
      return decision;
    }
    const std::pair<Scalar, Scalar> grid_best{best.left_position, best.right_position};

    // Pattern search from the best grid point: +-step on each axis, halving when nothing improves.
    const auto spacing = [&](const std::pair<Scalar, Scalar>& r) {
      return (r.second - r.first) / Scalar(2 * (parameters_.grid_size - 1));
    };
    Scalar step_left = spacing(left_range), step_right = spacing(right_range);
    for (int iteration = 0; iteration < parameters_.refine_iterations; ++iteration) {
      const ZoomEvaluation<Scalar> start = best;
      const auto clamp = [](Scalar p, const std::pair<Scalar, Scalar>& r) { return std::fmin(std::fmax(p, r.first), r.second); };
      if (parameters_.shared_zoom) {
        for (Scalar d : {-step_left, step_left}) {
          const Scalar p = clamp(start.left_position + d, left_range);
          consider(p, p);
        }
      } else {
        for (Scalar d : {-step_left, step_left}) consider(clamp(start.left_position + d, left_range), start.right_position);
        for (Scalar d : {-step_right, step_right}) consider(start.left_position, clamp(start.right_position + d, right_range));
      }
      if (!(best.score > start.score)) {
        step_left /= Scalar(2);
        step_right /= Scalar(2);
      }
    }
    static_cast<ZoomEvaluation<Scalar>&>(decision) = best;
    decision.status = ZoomStatus::ok;
    const Scalar position[2] = {best.left_position, best.right_position};
    const auto at = [](Scalar p, Scalar edge) {
      return std::isfinite(edge) && std::abs(p - edge) <= Scalar(1e-9) * (Scalar(1) + std::abs(edge));
    };
    const auto any_lens = [&](auto&& f) { return f(0) || f(1); };
    if (classifier_out_of_reach || (classifier.pending && without_classifier != grid_best)) {
      decision.bound = ZoomBound::classifier;
    } else if (without_floor != grid_best) {
      decision.bound = ZoomBound::visibility;
    } else if (any_lens([&](int s) { return at(position[s], texture_edge[s]); })) {
      decision.bound = ZoomBound::texture;
    } else if (any_lens([&](int s) { return at(position[s], reach_edge[s][0]) || at(position[s], reach_edge[s][1]); })) {
      decision.bound = ZoomBound::reach;
    }
    return decision;
  }

  /// Evaluates one action (left and right motor positions) for an input: what plan() compares.
  ZoomEvaluation<Scalar> evaluate(const ZoomPlanningInput<Scalar>& input, Scalar left_position,
                                  Scalar right_position) const {
    Linearisation lin;
    if (linearise(input, lin) != ZoomStatus::ok) return {};
    return evaluate(lin, input.classifier, lens_state(0, left_position), lens_state(1, right_position));
  }

 private:
  // The geometry of one decision, independent of the zoom: normalised image coordinates of the
  // predicted position and the 2x2 blocks of J P J^T (J: d(normalised)/d(position)).
  struct Linearisation {
    Eigen::Matrix<Scalar, 4, 1> normalised;
    Mat4 jpj;
    Scalar current_fx[2];
  };

  // One lens at one motor position: its intrinsics and pixel noise.
  struct LensState {
    Scalar position;
    geometry::PinholeIntrinsics<Scalar> k;
    Scalar sigma_px;
  };

  LensState lens_state(int side, Scalar position) const {
    return {position, lens_[side].intrinsics(position), lens_[side].sigma_px(position)};
  }

  static VisibilityEstimator<Scalar> make_estimator(const ZoomPlannerParameters<Scalar>& p) {
    std::mt19937_64 rng(p.seed);
    return VisibilityEstimator<Scalar>(std::max(1, p.monte_carlo_samples), rng, p.coupling_limit);
  }

  static int index(geometry::Side side) { return side == geometry::Side::left ? 0 : 1; }

  std::vector<Scalar> grid(const std::pair<Scalar, Scalar>& r) const {
    std::vector<Scalar> values;
    const int n = r.second > r.first ? parameters_.grid_size : 1;
    for (int i = 0; i < n; ++i) {
      values.push_back(n == 1 ? r.first : r.first + (r.second - r.first) * Scalar(i) / Scalar(n - 1));
    }
    return values;
  }

  ZoomStatus linearise(const ZoomPlanningInput<Scalar>& input, Linearisation& lin) const {
    if (!input.position.allFinite() || !input.position_covariance.allFinite() || !input.joints.all_finite() ||
        !std::isfinite(input.left_position) || !std::isfinite(input.right_position) || !(input.left_reach >= Scalar(0)) ||
        !(input.right_reach >= Scalar(0)) || !(input.max_left_focal_px > Scalar(0)) ||
        !(input.max_right_focal_px > Scalar(0))) {
      return ZoomStatus::invalid_input;
    }
    if (core::log_det_spd(input.position_covariance).status != core::MatrixStatus::ok) return ZoomStatus::invalid_input;
    Eigen::Matrix<Scalar, 4, 3> j;
    for (int side = 0; side < 2; ++side) {
      const auto pose = head_.head_from_camera(side == 0 ? geometry::Side::left : geometry::Side::right, input.joints);
      const Mat3 rt = pose.linear().transpose();
      const Vec3 xc = rt * (input.position - pose.translation());
      if (!(xc.z() > Scalar(1e-3))) return ZoomStatus::behind_cameras;
      const Scalar inv_z = Scalar(1) / xc.z();
      lin.normalised.template segment<2>(2 * side) << xc.x() * inv_z, xc.y() * inv_z;
      Eigen::Matrix<Scalar, 2, 3> d;
      d << inv_z, Scalar(0), -xc.x() * inv_z * inv_z, Scalar(0), inv_z, -xc.y() * inv_z * inv_z;
      j.template middleRows<2>(2 * side) = d * rt;
    }
    lin.jpj = j * input.position_covariance * j.transpose();
    lin.current_fx[0] = lens_[0].intrinsics(input.left_position).fx;
    lin.current_fx[1] = lens_[1].intrinsics(input.right_position).fx;
    return ZoomStatus::ok;
  }

  ZoomEvaluation<Scalar> evaluate(const Linearisation& lin, const ClassifierWeight<Scalar>& classifier,
                                  const LensState& l, const LensState& r_state) const {
    ZoomEvaluation<Scalar> e;
    e.left_position = l.position;
    e.right_position = r_state.position;
    const geometry::PinholeIntrinsics<Scalar> k[2] = {l.k, r_state.k};
    const Scalar variance[2] = {l.sigma_px * l.sigma_px, r_state.sigma_px * r_state.sigma_px};
    Eigen::Matrix<Scalar, 4, 1> scale, noise;
    scale << k[0].fx, k[0].fy, k[1].fx, k[1].fy;
    noise << variance[0], variance[0], variance[1], variance[1];
    const Mat4 hph = scale.asDiagonal() * lin.jpj * scale.asDiagonal();
    const Mat4 s = hph + Mat4(noise.asDiagonal());
    const Mat4 r = noise.asDiagonal();

    // Gains by the determinant lemma: log|S| - log|R| (4-D, and each camera's 2x2 block).
    const auto det_2 = [](const Mat4& m, int i) { return m(i, i) * m(i + 1, i + 1) - m(i, i + 1) * m(i + 1, i); };
    const Eigen::LLT<Mat4> llt(s);
    const Scalar root_det = llt.matrixLLT().diagonal().prod();
    e.gains.both = std::log(root_det * root_det / (variance[0] * variance[0] * variance[1] * variance[1]));
    e.gains.left = std::log(det_2(s, 0) / (variance[0] * variance[0]));
    e.gains.right = std::log(det_2(s, 2) / (variance[1] * variance[1]));

    ObservationPrediction<Scalar> prediction;
    prediction.mean << k[0].fx * lin.normalised(0) + k[0].cx, k[0].fy * lin.normalised(1) + k[0].cy,
        k[1].fx * lin.normalised(2) + k[1].cx, k[1].fy * lin.normalised(3) + k[1].cy;
    const Scalar inflation = parameters_.covariance_inflation * parameters_.covariance_inflation;
    prediction.covariance = inflation == Scalar(1) ? s : Mat4(inflation * hph + r);
    const Scalar margin_left = parameters_.template_half_size_px * k[0].fx / lin.current_fx[0];
    const Scalar margin_right = parameters_.template_half_size_px * k[1].fx / lin.current_fx[1];
    const auto window_left = SensorWindow<Scalar>::of(k[0], margin_left);
    const auto window_right = SensorWindow<Scalar>::of(k[1], margin_right);
    e.visibility = detail::paired_visibility_unchecked(prediction, window_left, window_right);
    if (e.visibility.cross_coupling > parameters_.coupling_limit) {
      e.visibility = estimator_.monte_carlo(prediction, window_left, window_right);
    }
    e.expected_gain = expected_information_gain(e.visibility, e.gains, parameters_.cases);
    e.score = zoom_score(e.expected_gain, classifier(l.position));
    return e;
  }

  geometry::StereoHead<Scalar> head_;
  geometry::ZoomLensModel<Scalar> lens_[2];
  ZoomPlannerParameters<Scalar> parameters_;
  VisibilityEstimator<Scalar> estimator_;
};

}  // namespace activesense::zoom
