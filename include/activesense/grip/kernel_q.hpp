#pragma once
/// \file
/// The continuous action-value function of eq. (12)-(14) of the paper: kernel (Nadaraya-Watson)
/// regression over all collected state-action pairs,
///   Q^(s, a) = sum K(d(theta(s, a), theta(s', a'))) Q(s', a') / sum K(d(...)),
/// with theta(s, a) = (class, (phi + delta phi) mod 2 pi) the pose that results from the action
/// (eq. (13)), d the distance of eq. (14) made circular (the printed |phi - phi'| ignores the
/// wrap at 360 degrees; here it is the shorter way round, infinite across classes), and the
/// Gaussian kernel K(x) = exp(-x^2 / D^2).
///
/// Efficiency: the samples of each class are kept sorted by theta, and the kernel is truncated
/// where its weight falls below `weight_floor` (eps), i.e. at |x| > D sqrt(-ln eps). One
/// evaluation costs O(log n + neighbours). Error bound of the truncation, reported with every
/// evaluation: if W is the kernel weight inside the window, n_out the samples outside it and
/// [y_min, y_max] the range of the class' values, then
///   |Q^_truncated - Q^_exact| <= (y_max - y_min) n_out eps / (W + n_out eps).
/// evaluate_exact() sums over every sample of the class, for tests and references.
///
/// Range: each class' values are summed in units of a power of two near their largest magnitude
/// (an exact rescaling, so the results are those of the plain sums, unless the rescaled values
/// become subnormal: a class whose values span about 2^1000), so that values up to the largest
/// Scalar give a finite Q^ instead of overflowing sums.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <vector>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"

namespace activesense::grip {

/// One regression sample: the class, the resulting pose theta = phi + delta phi (radians, any
/// real; wrapped on insertion), and the value there (the mean return of a state-action pair).
template <typename Scalar>
struct ThetaSample {
  int object_class;
  Scalar theta_rad;
  Scalar value;
};

/// Kernel width and truncation of eq. (12). Plain value type.
template <typename Scalar>
struct KernelParameters {
  Scalar width_rad = core::deg_to_rad(Scalar(5));  ///< D of K(x) = exp(-x^2 / D^2)
  Scalar weight_floor = Scalar(1e-8);              ///< eps: kernel weights below it are dropped

  void validate() const {
    core::require(width_rad > Scalar(0) && width_rad <= core::pi<Scalar>, "width_rad", width_rad,
                  "must lie in (0, pi]");
    core::require(weight_floor > Scalar(0) && weight_floor < Scalar(1), "weight_floor", weight_floor,
                  "must lie in (0, 1)");
  }

  /// |x| beyond which K(x) < eps: D sqrt(-ln eps), at most pi.
  Scalar cutoff_rad() const { return std::fmin(width_rad * std::sqrt(-std::log(weight_floor)), core::pi<Scalar>); }
};

/// Why an evaluation has no value.
enum class EvaluationStatus {
  ok,
  unknown_class,  ///< no samples of this class
  no_support,     ///< samples of the class exist, but none within the kernel's reach
  not_finite,     ///< the query was not finite
};

/// A kernel-regression estimate with the weight behind it and the truncation error bound.
template <typename Scalar>
struct Estimate {
  Scalar value = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar weight_sum = Scalar(0);    ///< W: sum of kernel weights used
  Scalar error_bound = Scalar(0);   ///< bound on |truncated - exact|
  std::size_t neighbours = 0;       ///< samples summed
  EvaluationStatus status = EvaluationStatus::not_finite;

  bool ok() const { return status == EvaluationStatus::ok; }
};

/// The raw sums behind an estimate at theta, with their derivatives in theta: the numerator
/// sum K_i y_i, the denominator sum K_i, and d/dtheta of both (K_i' = -2 x_i K_i / D with
/// x_i = (theta - theta_i) / D, signed the shorter way round). Used to interpolate Q^ between
/// grid points (cubic Hermite) in the policy search. `weighted` and `d_weighted` are in units of
/// 2^value_exponent (see the range note above): a ratio of the sums is a value after
/// `std::ldexp(ratio, value_exponent)`.
template <typename Scalar>
struct KernelSums {
  Scalar weighted = Scalar(0);
  Scalar weight = Scalar(0);
  Scalar d_weighted = Scalar(0);
  Scalar d_weight = Scalar(0);
  std::size_t neighbours = 0;
  int value_exponent = 0;
  Scalar lowest = Scalar(0);   ///< the class's smallest value, in units of 2^value_exponent
  Scalar highest = Scalar(0);  ///< the class's largest value, in units of 2^value_exponent

  /// A ratio of the sums (in units of 2^value_exponent) as a value, clamped to the class's
  /// values: a weighted mean lies within them, the clamp removes rounding past them.
  Scalar value(Scalar ratio) const { return std::ldexp(std::clamp(ratio, lowest, highest), value_exponent); }
  /// A ratio as a value, clamped only where it would overflow past the largest Scalar (the
  /// policy's interpolated ratios may overshoot the values a little; elsewhere they are kept).
  Scalar finite_value(Scalar ratio) const {
    const Scalar v = std::ldexp(ratio, value_exponent);
    return std::isfinite(v) ? v : value(ratio);
  }
};

/// Nadaraya-Watson regression on the circle, per class. Immutable after construction; safe to
/// share between threads.
template <typename Scalar>
class KernelRegression {
 public:
  /// Throws core::InvalidArgument for invalid parameters or non-finite samples.
  KernelRegression(const std::vector<ThetaSample<Scalar>>& samples, KernelParameters<Scalar> parameters)
      : parameters_(parameters), cutoff_(parameters.cutoff_rad()) {
    parameters_.validate();
    for (const auto& sample : samples) {
      core::require_finite("theta_rad", sample.theta_rad);
      core::require_finite("value", sample.value);
      auto& c = classes_[sample.object_class];
      c.points.push_back({core::wrap_two_pi(sample.theta_rad), sample.value});
    }
    for (auto& [id, c] : classes_) {
      std::sort(c.points.begin(), c.points.end(), [](const Point& a, const Point& b) { return a.theta < b.theta; });
      c.min_value = c.max_value = c.points.front().value;
      for (const auto& p : c.points) {
        c.min_value = std::min(c.min_value, p.value);
        c.max_value = std::max(c.max_value, p.value);
      }
      const Scalar largest = std::fmax(std::abs(c.min_value), std::abs(c.max_value));
      c.exponent = largest > Scalar(1) ? std::ilogb(largest) : 0;
      for (auto& p : c.points) p.value = std::ldexp(p.value, -c.exponent);
    }
  }

  const KernelParameters<Scalar>& parameters() const { return parameters_; }

  /// The classes that have samples, ascending.
  std::vector<int> classes() const {
    std::vector<int> ids;
    for (const auto& entry : classes_) ids.push_back(entry.first);
    return ids;
  }

  /// The number of samples of a class.
  std::size_t size(int object_class) const {
    const auto it = classes_.find(object_class);
    return it == classes_.end() ? 0 : it->second.points.size();
  }

  /// The truncated estimate at pose theta of a class: O(log n + neighbours).
  Estimate<Scalar> evaluate(int object_class, Scalar theta_rad) const { return estimate(object_class, theta_rad, true); }

  /// The truncated sums and their theta-derivatives at pose theta (zero for an unknown class).
  KernelSums<Scalar> sums(int object_class, Scalar theta_rad) const {
    const auto it = classes_.find(object_class);
    if (it == classes_.end() || !std::isfinite(theta_rad)) return {};
    return accumulate(it->second, core::wrap_two_pi(theta_rad), true);
  }

  /// The untruncated estimate: every sample of the class (O(n)), for tests and references.
  Estimate<Scalar> evaluate_exact(int object_class, Scalar theta_rad) const {
    return estimate(object_class, theta_rad, false);
  }

 private:
  struct Point {
    Scalar theta;   // wrapped to [0, 2 pi)
    Scalar value;
  };
  struct ClassSamples {
    std::vector<Point> points;  // sorted by theta; values in units of 2^exponent
    Scalar min_value = Scalar(0);  // in units of 1
    Scalar max_value = Scalar(0);
    int exponent = 0;  // the values' scale: |value| < 2^(exponent + 1)
  };

  Estimate<Scalar> estimate(int object_class, Scalar theta_rad, bool truncated) const {
    Estimate<Scalar> e;
    if (!std::isfinite(theta_rad)) return e;
    const auto it = classes_.find(object_class);
    if (it == classes_.end()) {
      e.status = EvaluationStatus::unknown_class;
      return e;
    }
    const KernelSums<Scalar> k = accumulate(it->second, core::wrap_two_pi(theta_rad), truncated);
    e.weight_sum = k.weight;
    e.neighbours = k.neighbours;
    // Every sample left out has a kernel weight below eps.
    const Scalar eps_mass = Scalar(it->second.points.size() - k.neighbours) * parameters_.weight_floor;
    const ClassSamples& c = it->second;
    const Scalar range = std::ldexp(c.max_value, -c.exponent) - std::ldexp(c.min_value, -c.exponent);
    e.error_bound = std::ldexp(range * eps_mass / (k.weight + eps_mass), c.exponent);
    if (!(k.weight > Scalar(0))) {
      e.status = EvaluationStatus::no_support;
      return e;
    }
    e.value = k.value(k.weighted / k.weight);
    e.status = EvaluationStatus::ok;
    return e;
  }

  KernelSums<Scalar> accumulate(const ClassSamples& samples, Scalar theta, bool truncated) const {
    const auto& points = samples.points;
    KernelSums<Scalar> k;
    k.value_exponent = samples.exponent;
    k.lowest = std::ldexp(samples.min_value, -samples.exponent);
    k.highest = std::ldexp(samples.max_value, -samples.exponent);
    const auto add = [&](const Point& p) {
      const Scalar x = core::circular_difference(theta, p.theta) / parameters_.width_rad;
      const Scalar w = std::exp(-x * x);
      const Scalar dw = Scalar(-2) * x * w / parameters_.width_rad;
      k.weighted += w * p.value;
      k.weight += w;
      k.d_weighted += dw * p.value;
      k.d_weight += dw;
      ++k.neighbours;
    };
    // The window [theta - cutoff, theta + cutoff] on the circle: up to two ranges of the sorted
    // array; the whole array when the window covers the circle or no truncation is asked for.
    const auto range = [&](Scalar from, Scalar to) {
      auto first = std::lower_bound(points.begin(), points.end(), from,
                                    [](const Point& p, Scalar v) { return p.theta < v; });
      for (auto p = first; p != points.end() && p->theta <= to; ++p) add(*p);
    };
    const Scalar lo = theta - cutoff_, hi = theta + cutoff_;
    if (!truncated || Scalar(2) * cutoff_ >= core::two_pi<Scalar>) {
      for (const auto& p : points) add(p);
    } else if (lo < Scalar(0)) {
      range(lo + core::two_pi<Scalar>, core::two_pi<Scalar>);
      range(Scalar(0), hi);
    } else if (hi >= core::two_pi<Scalar>) {
      range(lo, core::two_pi<Scalar>);
      range(Scalar(0), hi - core::two_pi<Scalar>);
    } else {
      range(lo, hi);
    }
    return k;
  }

  KernelParameters<Scalar> parameters_;
  Scalar cutoff_;
  std::map<int, ClassSamples> classes_;
};

}  // namespace activesense::grip
