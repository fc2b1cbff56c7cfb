#pragma once
/// \file
/// The region tracker of Hager and Belhumeur (PAMI 1998) at one pyramid level, with the paper's
/// motion model (section 2.1): image translation u and one relative scale s, f(x; u, s) = s x + u
/// for x relative to the template centre.
///
/// Inverse-compositional formulation with a fixed Jacobian: the steepest-descent images
/// J = [T_x, T_y, T_x x + T_y y] of the template are computed once, and with gain/bias
/// compensation projected onto the orthogonal complement of span{T, 1}, so that the 3xN matrix
/// M = (J'^T J')^-1 J'^T yields the geometric update b = M (I(f(x)) - T(x)) unaffected by a gain
/// or bias change, at no per-iteration cost. The update is exact for this warp group:
/// u <- u - s (b0, b1) / (1 + b2), s <- s / (1 + b2). Optional robust weighting (Huber or Tukey,
/// by iteratively reweighted least squares on the 5 parameters) against partial occlusion. The
/// warp is sampled separably: one pair of bilinear weights per row and per column.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "activesense/core/check.hpp"

namespace activesense::vision {

/// Robust weighting of the residuals.
enum class RobustLoss { none, huber, tukey };

/// Iteration control of one level. Plain value type with documented defaults.
struct RegionTrackerParameters {
  int max_iterations = 20;    ///< iteration cap per level
  float stop_px = 0.005f;     ///< stop when the template border moves less (in the level's pixels)
  float coarse_stop_px = 0.05f;  ///< the same on the coarser levels, whose estimate only starts the next
  bool gain_bias = true;      ///< compensate an affine change of brightness
  RobustLoss robust = RobustLoss::none;
  float huber_k = 1.345f;     ///< Huber's constant, in robust standard deviations of the residuals
  float tukey_c = 4.685f;     ///< Tukey's constant, likewise
  float robust_sigma_max = 8.0f;  ///< cap on the residuals' robust sd (grey levels), so that a
                                  ///< misaligned start does not make every residual an inlier

  void validate() const {
    core::require(max_iterations >= 1, "max_iterations", max_iterations, "must be at least 1");
    core::require_positive("stop_px", stop_px);
    core::require_positive("coarse_stop_px", coarse_stop_px);
    core::require_positive("huber_k", huber_k);
    core::require_positive("tukey_c", tukey_c);
  }
};

/// The outcome of iterating one level.
struct LevelResult {
  float ux = 0.0f, uy = 0.0f, scale = 1.0f;  ///< in the level's image pixels
  int iterations = 0;
  float rms_residual = 0.0f;    ///< after gain/bias fitting, grey levels
  float inlier_ratio = 1.0f;    ///< robust weight > 0.5 (1 without robust weighting)
  bool inside = true;           ///< every sample fell inside the level buffer
  bool finite = true;
};

/// The template of one level with its precomputed matrices, and the buffers of its iterations.
/// configure() allocates; build() and track() do not. Not safe for concurrent use.
class LevelTemplate {
 public:
  /// Allocates for a template of w x h samples (at least 2 x 2).
  void configure(int w, int h) {
    core::require(w >= 2 && h >= 2, "template size", w * h, "must be at least 2 x 2");
    w_ = w;
    h_ = h;
    const std::size_t n = std::size_t(w) * std::size_t(h);
    offset_x_.resize(std::size_t(w));
    offset_y_.resize(std::size_t(h));
    for (int c = 0; c < w; ++c) offset_x_[std::size_t(c)] = float(c) - float(w - 1) / 2.0f;
    for (int r = 0; r < h; ++r) offset_y_[std::size_t(r)] = float(r) - float(h - 1) / 2.0f;
    values_.resize(n);
    warped_.resize(n);
    residual_.resize(n);
    weights_.resize(n);
    sorted_.resize(n);
    jacobian_.resize(n, 5);
    update_.resize(3, Eigen::Index(n));
    translation_update_.resize(2, Eigen::Index(n));
    col_index_.resize(std::size_t(w));
    col_weight_.resize(std::size_t(w));
    row_index_.resize(std::size_t(h));
    row_weight_.resize(std::size_t(h));
    // Rows for the horizontal pass of the warp: enough for scales up to 4.
    horizontal_.resize(std::size_t(4 * h + 4) * std::size_t(w));
    radius_ = std::hypot(offset_x_.back(), offset_y_.back());
  }

  int width() const { return w_; }
  int height() const { return h_; }
  const std::vector<float>& values() const { return values_; }

  /// Samples the template centred at `centre` (image pixels of this level) from a level buffer
  /// whose pixel (0, 0) is at image pixel `origin`, and precomputes the update matrix. Returns
  /// false when the template has no texture (a singular update matrix) or leaves the buffer.
  bool build(const cv::Mat& level, cv::Point origin, float cx, float cy, bool gain_bias) {
    // Values and central-difference gradients, sampled bilinearly.
    bool inside = true;
    for (int r = 0; r < h_; ++r) {
      for (int c = 0; c < w_; ++c) {
        const float x = cx + offset_x_[std::size_t(c)] - float(origin.x);
        const float y = cy + offset_y_[std::size_t(r)] - float(origin.y);
        const int i = r * w_ + c;
        values_[std::size_t(i)] = sample(level, x, y, inside);
        const float gx = 0.5f * (sample(level, x + 1.0f, y, inside) - sample(level, x - 1.0f, y, inside));
        const float gy = 0.5f * (sample(level, x, y + 1.0f, inside) - sample(level, x, y - 1.0f, inside));
        jacobian_(i, 0) = gx;
        jacobian_(i, 1) = gy;
        jacobian_(i, 2) = gx * offset_x_[std::size_t(c)] + gy * offset_y_[std::size_t(r)];
        jacobian_(i, 3) = values_[std::size_t(i)];
        jacobian_(i, 4) = 1.0f;
      }
    }
    if (!inside) return false;
    // A template without texture (grey-level variance below 0.01) cannot be tracked.
    const Eigen::Map<const Eigen::VectorXf> t(values_.data(), Eigen::Index(values_.size()));
    if (!((t.array() - t.mean()).square().mean() > 0.01f)) return false;
    // Project the geometric columns off span{T, 1} when compensating gain and bias.
    Eigen::MatrixXf geometric = jacobian_.leftCols<3>();
    if (gain_bias) {
      const auto basis = jacobian_.rightCols<2>();
      const Eigen::Matrix2f gram = basis.transpose() * basis;
      geometric -= basis * gram.ldlt().solve(basis.transpose() * geometric);
    }
    const Eigen::Matrix3f normal = geometric.transpose() * geometric;
    const Eigen::LDLT<Eigen::Matrix3f> ldlt(normal);
    const auto pivots = ldlt.vectorD();
    if (ldlt.info() != Eigen::Success || !(pivots.minCoeff() > 1e-6f * pivots.maxCoeff())) return false;
    update_ = ldlt.solve(geometric.transpose());
    // Translation only, for the levels where the template is too small to fix the scale.
    const Eigen::Matrix2f normal2 = normal.topLeftCorner<2, 2>();
    translation_update_ = normal2.ldlt().solve(geometric.leftCols<2>().transpose());
    // b = M I(f(x)) - M T: M T once here (zero up to rounding when M annihilates T).
    update_of_template_ = update_ * t;
    translation_update_of_template_ = translation_update_ * t;
    sum_t_ = double(t.sum());
    sum_tt_ = double(t.cast<double>().squaredNorm());
    gain_bias_ = gain_bias;
    return true;
  }

  /// Iterates from (ux, uy, s) (this level's image pixels) on a level buffer whose pixel (0, 0)
  /// is at image pixel `origin`. With `translation_only` the scale is held (used on the coarse
  /// levels, whose small templates determine the scale poorly); `coarse` stops at
  /// coarse_stop_px instead of stop_px.
  LevelResult track(const cv::Mat& level, cv::Point origin, float ux, float uy, float s,
                    const RegionTrackerParameters& p, bool translation_only = false, bool coarse = false) {
    const float stop_px = coarse ? p.coarse_stop_px : p.stop_px;
    LevelResult result;
    float best_error = std::numeric_limits<float>::infinity();
    float best_ux = ux, best_uy = uy, best_s = s;
    float step = 1.0f;  // halved when a step makes the error grow
    Eigen::Vector3f b = Eigen::Vector3f::Zero();
    for (int iteration = 0; iteration < p.max_iterations; ++iteration) {
      result.iterations = iteration + 1;
      bool inside = true;
      warp(level, origin, ux, uy, s, inside);
      const float error = photometric_residual(p.robust != RobustLoss::none);
      if (!std::isfinite(error)) {
        result.finite = false;
        break;
      }
      if (error > best_error * (1.0f + 1e-6f)) {
        // Reject the step: back to the best parameters, half the step.
        ux = best_ux;
        uy = best_uy;
        s = best_s;
        step *= 0.5f;
        if (step < 0.1f) break;
      } else {
        best_error = error;
        best_ux = ux;
        best_uy = uy;
        best_s = s;
        result.inside = inside;
        b = p.robust == RobustLoss::none ? solve_fixed(translation_only) : solve_robust(p, result.inlier_ratio);
        if (translation_only) b(2) = 0.0f;
        step = 1.0f;
      }
      const Eigen::Vector3f applied = step * b;
      if (!applied.allFinite() || !(1.0f + applied(2) > 0.1f)) {
        result.finite = applied.allFinite();
        break;
      }
      // Inverse composition: u <- u - s (b0, b1) / (1 + b2), s <- s / (1 + b2).
      ux = best_ux - best_s * applied(0) / (1.0f + applied(2));
      uy = best_uy - best_s * applied(1) / (1.0f + applied(2));
      s = best_s / (1.0f + applied(2));
      const float border_motion = best_s * (std::hypot(applied(0), applied(1)) + std::abs(applied(2)) * radius_);
      if (border_motion < stop_px) {
        // Converged: accept the last step without another sample.
        best_ux = ux;
        best_uy = uy;
        best_s = s;
        break;
      }
    }
    result.ux = best_ux;
    result.uy = best_uy;
    result.scale = best_s;
    result.rms_residual = std::sqrt(best_error / float(values_.size()));
    return result;
  }

  /// An exhaustive search over whole-pixel translations within `radius` of (ux, uy) at scale s
  /// for the highest ZNCC (not the brightness-fitted residual, which a flat patch minimises);
  /// moves (ux, uy) to the best offset. Run on the coarsest level before the iterations, it
  /// widens their basin of convergence by the search radius.
  void search(const cv::Mat& level, cv::Point origin, float& ux, float& uy, float s, int radius) {
    float best = -std::numeric_limits<float>::infinity();
    int best_dx = 0, best_dy = 0;
    const auto consider = [&](int dx, int dy) {
      bool inside = true;
      warp(level, origin, ux + float(dx), uy + float(dy), s, inside);
      if (!inside) return;
      const float score = correlation();
      if (score > best) {
        best = score;
        best_dx = dx;
        best_dy = dy;
      }
    };
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) consider(dx, dy);
    }
    ux += float(best_dx);
    uy += float(best_dy);
  }

  /// The zero-mean normalised cross-correlation of the template with the image under (u, s),
  /// from vectorised sums over the warped samples and the template's precomputed ones.
  float zncc(const cv::Mat& level, cv::Point origin, float ux, float uy, float s) {
    bool inside = true;
    warp(level, origin, ux, uy, s, inside);
    return correlation();
  }

 private:
  // The ZNCC of the template with the warped samples.
  float correlation() const {
    const Eigen::Map<const Eigen::VectorXf> w(warped_.data(), Eigen::Index(warped_.size()));
    const Eigen::Map<const Eigen::VectorXf> t(values_.data(), Eigen::Index(values_.size()));
    const double n = double(values_.size());
    const double si = double(w.sum()), sii = double(w.squaredNorm()), sti = double(w.dot(t));
    const double st = n * sum_tt_ - sum_t_ * sum_t_, ss = n * sii - si * si;
    return st > 0.0 && ss > 0.0 ? float((n * sti - sum_t_ * si) / std::sqrt(st * ss)) : 0.0f;
  }

  static float sample(const cv::Mat& image, float x, float y, bool& inside) {
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= image.cols || y0 + 1 >= image.rows) {
      inside = false;
      const int cx = std::clamp(x0, 0, image.cols - 1), cy = std::clamp(y0, 0, image.rows - 1);
      return image.at<float>(cy, cx);
    }
    const float ax = x - float(x0), ay = y - float(y0);
    const float* r0 = image.ptr<float>(y0);
    const float* r1 = image.ptr<float>(y0 + 1);
    return (1.0f - ay) * ((1.0f - ax) * r0[x0] + ax * r0[x0 + 1]) + ay * ((1.0f - ax) * r1[x0] + ax * r1[x0 + 1]);
  }

  // I(f(x)) for every sample, separably: one index and weight per column and per row.
  void warp(const cv::Mat& level, cv::Point origin, float ux, float uy, float s, bool& inside) {
    const auto axis = [&](const std::vector<float>& offsets, float u, float o, int size, std::vector<int>& index,
                          std::vector<float>& weight) {
      for (std::size_t j = 0; j < offsets.size(); ++j) {
        const float x = s * offsets[j] + u - o;
        int i0 = int(std::floor(x));
        float a = x - float(i0);
        if (i0 < 0 || i0 + 1 >= size || !std::isfinite(x)) {
          inside = false;
          i0 = std::clamp(std::isfinite(x) ? i0 : 0, 0, size - 2);
          a = std::clamp(a, 0.0f, 1.0f);
          if (!std::isfinite(a)) a = 0.0f;
        }
        index[j] = i0;
        weight[j] = a;
      }
    };
    axis(offset_x_, ux, float(origin.x), level.cols, col_index_, col_weight_);
    axis(offset_y_, uy, float(origin.y), level.rows, row_index_, row_weight_);
    // Horizontally first, once per source row the samples need (the columns' indices and
    // weights are the same for every row), then vertically, contiguous and vectorisable.
    const int first_row = row_index_.front(), rows = row_index_.back() + 2 - first_row;
    if (rows > 0 && std::size_t(rows) * std::size_t(w_) <= horizontal_.size()) {
      for (int y = 0; y < rows; ++y) {
        const float* src = level.ptr<float>(first_row + y);
        float* out = &horizontal_[std::size_t(y * w_)];
        for (int c = 0; c < w_; ++c) {
          const int x0 = col_index_[std::size_t(c)];
          out[c] = src[x0] + col_weight_[std::size_t(c)] * (src[x0 + 1] - src[x0]);
        }
      }
      for (int r = 0; r < h_; ++r) {
        const float ay = row_weight_[std::size_t(r)];
        const float* top = &horizontal_[std::size_t((row_index_[std::size_t(r)] - first_row) * w_)];
        const float* bottom = top + w_;
        float* out = &warped_[std::size_t(r * w_)];
        for (int c = 0; c < w_; ++c) out[c] = top[c] + ay * (bottom[c] - top[c]);
      }
      return;
    }
    // A scale beyond the row buffer (or rows out of order): bilinear sample by sample.
    for (int r = 0; r < h_; ++r) {
      const float ay = row_weight_[std::size_t(r)];
      const float* r0 = level.ptr<float>(row_index_[std::size_t(r)]);
      const float* r1 = r0 + level.step1();
      float* out = &warped_[std::size_t(r * w_)];
      for (int c = 0; c < w_; ++c) {
        const int x0 = col_index_[std::size_t(c)];
        const float ax = col_weight_[std::size_t(c)];
        const float top = r0[x0] + ax * (r0[x0 + 1] - r0[x0]);
        const float bottom = r1[x0] + ax * (r1[x0 + 1] - r1[x0]);
        out[c] = top + ay * (bottom - top);
      }
    }
  }

  // The sum of squares of the residual after the best affine brightness fit (when compensating),
  // by vectorised reductions over the warped samples (the template's sums are precomputed); the
  // residuals themselves are stored only for the robust weights.
  float photometric_residual(bool store) {
    const Eigen::Map<const Eigen::VectorXf> w(warped_.data(), Eigen::Index(warped_.size()));
    const Eigen::Map<const Eigen::VectorXf> t(values_.data(), Eigen::Index(values_.size()));
    const double n = double(values_.size());
    float gain = 1.0f, bias = 0.0f;
    if (gain_bias_) {
      const double si = double(w.sum()), sti = double(w.dot(t));
      const double det = n * sum_tt_ - sum_t_ * sum_t_;
      if (det > 0.0) {
        gain = float((n * sti - sum_t_ * si) / det);
        bias = float((si - double(gain) * sum_t_) / n);
      }
    }
    if (!store) return ((w - gain * t).array() - bias).square().sum();
    Eigen::Map<Eigen::VectorXf> residual(residual_.data(), Eigen::Index(residual_.size()));
    residual = (w - gain * t).array() - bias;
    return residual.squaredNorm();
  }

  // b = M (I(f(x)) - T): M annihilates span{T, 1}, so the gain/bias residual need not be removed.
  Eigen::Vector3f solve_fixed(bool translation_only) {
    const Eigen::Map<const Eigen::VectorXf> warped(warped_.data(), Eigen::Index(warped_.size()));
    Eigen::Vector3f b = Eigen::Vector3f::Zero();
    if (translation_only) {
      b.head<2>().noalias() = translation_update_ * warped;
      b.head<2>() -= translation_update_of_template_;
      return b;
    }
    b.noalias() = update_ * warped;
    return b - update_of_template_;
  }

  // IRLS on the 5 parameters with Huber or Tukey weights of the brightness-fitted residuals.
  Eigen::Vector3f solve_robust(const RegionTrackerParameters& p, float& inlier_ratio) {
    const std::size_t n = residual_.size();
    for (std::size_t i = 0; i < n; ++i) sorted_[i] = std::abs(residual_[i]);
    std::nth_element(sorted_.begin(), sorted_.begin() + std::ptrdiff_t(n / 2), sorted_.end());
    const float sigma = std::clamp(1.4826f * sorted_[n / 2], 1e-3f, p.robust_sigma_max);
    std::size_t inliers = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float r = std::abs(residual_[i]);
      float w;
      if (p.robust == RobustLoss::huber) {
        const float k = p.huber_k * sigma;
        w = r <= k ? 1.0f : k / r;
      } else {
        const float t = r / (p.tukey_c * sigma);
        w = t < 1.0f ? (1.0f - t * t) * (1.0f - t * t) : 0.0f;
      }
      weights_[i] = w;
      inliers += w > 0.5f;
    }
    inlier_ratio = float(inliers) / float(n);
    // Weighted normal equations of [geometric, gain, bias]; without gain/bias compensation the
    // last two parameters are pinned to zero. Fixed size: no allocation.
    Eigen::Matrix<float, 5, 5> normal = Eigen::Matrix<float, 5, 5>::Zero();
    Eigen::Matrix<float, 5, 1> rhs = Eigen::Matrix<float, 5, 1>::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Matrix<float, 1, 5> j = jacobian_.row(Eigen::Index(i));
      const float e = warped_[i] - values_[i];
      normal.noalias() += weights_[i] * j.transpose() * j;
      rhs.noalias() += (weights_[i] * e) * j.transpose();
    }
    if (!gain_bias_) {
      normal.bottomRows<2>().setZero();
      normal.rightCols<2>().setZero();
      normal.bottomRightCorner<2, 2>().setIdentity();
      rhs.tail<2>().setZero();
    }
    const Eigen::Matrix<float, 5, 1> solution = Eigen::LDLT<Eigen::Matrix<float, 5, 5>>(normal).solve(rhs);
    return solution.head<3>();
  }

  int w_ = 0, h_ = 0;
  float radius_ = 0.0f;
  bool gain_bias_ = true;
  std::vector<float> offset_x_, offset_y_, values_, warped_, residual_, weights_, sorted_;
  Eigen::Matrix<float, Eigen::Dynamic, 5> jacobian_;  // [Tx, Ty, Tx x + Ty y, T, 1]
  // M (3 x N) and the translation-only M (2 x N), row-major: each row a dot product with the
  // warped samples.
  Eigen::Matrix<float, 3, Eigen::Dynamic, Eigen::RowMajor> update_;
  Eigen::Matrix<float, 2, Eigen::Dynamic, Eigen::RowMajor> translation_update_;
  Eigen::Vector3f update_of_template_ = Eigen::Vector3f::Zero();
  Eigen::Vector2f translation_update_of_template_ = Eigen::Vector2f::Zero();
  double sum_t_ = 0.0, sum_tt_ = 0.0;
  std::vector<int> col_index_, row_index_;
  std::vector<float> col_weight_, row_weight_;
  std::vector<float> horizontal_;  // the warp's horizontal pass, one row per source row
};

}  // namespace activesense::vision
