#pragma once
/// \file
/// Monotone piecewise-cubic Hermite interpolation (Fritsch and Carlson, 1980; "PCHIP"), with
/// its inverse for strictly monotone data. Used for calibration tables, e.g. lens motor
/// position -> focal length, where an interpolant that overshoots would make the table's
/// inverse ambiguous.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "activesense/core/check.hpp"

namespace activesense::core {

/// y(x) through the knots (x_i, y_i), x strictly increasing; C1, and monotone wherever the data
/// are. Outside [x_0, x_n] it holds the end values. Immutable after construction; safe to share
/// between threads.
template <typename Scalar>
class MonotoneCubic {
 public:
  /// Throws InvalidArgument unless there are at least 2 knots, x is strictly increasing and all
  /// values are finite.
  MonotoneCubic(std::vector<Scalar> x, std::vector<Scalar> y) : x_(std::move(x)), y_(std::move(y)) {
    require(x_.size() >= 2, "knots", x_.size(), "must number at least 2");
    require(x_.size() == y_.size(), "values", y_.size(),
            "must number as many as the knots (" + std::to_string(x_.size()) + ")");
    for (std::size_t i = 0; i < x_.size(); ++i) {
      require_finite("knot", x_[i]);
      require_finite("value", y_[i]);
      if (i > 0) require(x_[i] > x_[i - 1], "knot", x_[i], "must be larger than the one before");
    }
    compute_slopes();
  }

  Scalar front() const { return x_.front(); }
  Scalar back() const { return x_.back(); }
  const std::vector<Scalar>& knots() const { return x_; }
  const std::vector<Scalar>& values() const { return y_; }

  /// y(x), clamped to the end values outside the knots. NaN for NaN input.
  Scalar operator()(Scalar x) const {
    if (std::isnan(x)) return x;
    if (x <= x_.front()) return y_.front();
    if (x >= x_.back()) return y_.back();
    const std::size_t i = segment(x);
    const Scalar h = x_[i + 1] - x_[i];
    const Scalar t = (x - x_[i]) / h;
    const Scalar t2 = t * t;
    const Scalar t3 = t2 * t;
    return (Scalar(2) * t3 - Scalar(3) * t2 + Scalar(1)) * y_[i] + (t3 - Scalar(2) * t2 + t) * h * m_[i] +
           (Scalar(-2) * t3 + Scalar(3) * t2) * y_[i + 1] + (t3 - t2) * h * m_[i + 1];
  }

  /// True when the values are strictly increasing or strictly decreasing, so that inverse()
  /// exists.
  bool strictly_monotone() const {
    bool up = true, down = true;
    for (std::size_t i = 1; i < y_.size(); ++i) {
      up = up && y_[i] > y_[i - 1];
      down = down && y_[i] < y_[i - 1];
    }
    return up || down;
  }

  /// The x with y(x) = y, for strictly monotone data; y outside the range of values is clamped
  /// to the end knots. Throws InvalidArgument when the data are not strictly monotone.
  Scalar inverse(Scalar y) const {
    require(strictly_monotone(), "values", y_.size(), "must be strictly monotone to invert");
    if (std::isnan(y)) return y;
    const bool up = y_.back() > y_.front();
    const auto below = [up](Scalar a, Scalar b) { return up ? a < b : a > b; };
    if (!below(y_.front(), y)) return x_.front();
    if (!below(y, y_.back())) return x_.back();
    std::size_t i = 0;
    while (below(y_[i + 1], y)) ++i;
    // Bisection on the monotone segment: exact to the last bit of x in ~60 steps.
    Scalar lo = x_[i], hi = x_[i + 1];
    for (int iteration = 0; iteration < 200 && lo < hi; ++iteration) {
      const Scalar mid = lo + (hi - lo) / Scalar(2);
      if (mid <= lo || mid >= hi) break;
      (below((*this)(mid), y) ? lo : hi) = mid;
    }
    return std::abs((*this)(lo) - y) <= std::abs((*this)(hi) - y) ? lo : hi;
  }

 private:
  std::size_t segment(Scalar x) const {
    const auto it = std::upper_bound(x_.begin(), x_.end(), x);
    return std::size_t(std::max<std::ptrdiff_t>(0, (it - x_.begin()) - 1));
  }

  // Fritsch-Carlson slopes: harmonic mean of the neighbouring secants where they agree in sign,
  // zero where they do not, one-sided three-point formula at the ends (limited likewise).
  void compute_slopes() {
    const std::size_t n = x_.size();
    std::vector<Scalar> h(n - 1), delta(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      h[i] = x_[i + 1] - x_[i];
      delta[i] = (y_[i + 1] - y_[i]) / h[i];
    }
    m_.assign(n, Scalar(0));
    if (n == 2) {
      m_[0] = m_[1] = delta[0];
      return;
    }
    for (std::size_t i = 1; i + 1 < n; ++i) {
      if (delta[i - 1] * delta[i] > Scalar(0)) {
        const Scalar w1 = Scalar(2) * h[i] + h[i - 1];
        const Scalar w2 = h[i] + Scalar(2) * h[i - 1];
        m_[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
      }
    }
    const auto end_slope = [](Scalar h0, Scalar h1, Scalar d0, Scalar d1) {
      Scalar m = ((Scalar(2) * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
      if (m * d0 <= Scalar(0)) return Scalar(0);
      if (d0 * d1 <= Scalar(0) && std::abs(m) > std::abs(Scalar(3) * d0)) return Scalar(3) * d0;
      return m;
    };
    m_[0] = end_slope(h[0], h[1], delta[0], delta[1]);
    m_[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  }

  std::vector<Scalar> x_;
  std::vector<Scalar> y_;
  std::vector<Scalar> m_;  // slopes at the knots
};

}  // namespace activesense::core
