#pragma once
/// \file
/// An image pyramid built only around a region of interest, in buffers allocated once: what
/// makes the hierarchical tracker of section 2.1 (Fig. 3 of the paper) fast. Level 0 is the
/// region of the source image as float; level l is level l-1 smoothed with the 5-tap binomial
/// kernel [1 4 6 4 1] / 16 (cv::pyrDown's) and decimated keeping the even samples, so that a
/// point at x in level-0 image pixels is at exactly x / 2^l in level-l image pixels (pixel
/// (0, 0) is the centre of the top-left pixel). The region's origin is snapped to a multiple of
/// 2^(levels-1) to keep that relation exact; pixels outside the image repeat the border.

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>

#include "activesense/core/check.hpp"

namespace activesense::vision {

/// The ROI pyramid. configure() allocates buffers for the largest region; build() fills a
/// region of any size up to that without allocating (the levels are views into the buffers).
/// Not safe for concurrent use; one per tracker.
class RoiPyramid {
 public:
  /// Allocates `levels` buffers for a level-0 region of `size` (each side rounded up to a
  /// multiple of 2^(levels-1)). Throws core::InvalidArgument for levels outside 1..8 or an
  /// empty size.
  void configure(int levels, cv::Size size) {
    core::require(levels >= 1 && levels <= 8, "levels", levels, "must lie in [1, 8]");
    core::require(size.width >= 1 && size.height >= 1, "roi size", size.area(), "must not be empty");
    const int block = 1 << (levels - 1);
    size.width = (size.width + block - 1) / block * block;
    size.height = (size.height + block - 1) / block * block;
    buffers_.assign(std::size_t(levels), cv::Mat());
    levels_.assign(std::size_t(levels), cv::Mat());
    for (int l = 0; l < levels; ++l) buffers_[std::size_t(l)].create(size.height >> l, size.width >> l, CV_32F);
    row_buffer_.create(size.height / 2 + 1, size.width, CV_32F);
  }

  /// The largest level-0 region build() accepts.
  cv::Size capacity() const { return buffers_.empty() ? cv::Size() : buffers_.front().size(); }

  int levels() const { return int(levels_.size()); }
  cv::Size size() const { return levels_.empty() ? cv::Size() : levels_.front().size(); }
  const cv::Mat& level(int l) const { return levels_[std::size_t(l)]; }

  /// Image coordinates (in level-l pixels) of the buffer's pixel (0, 0) at level l.
  cv::Point origin(int l) const { return {origin_.x >> l, origin_.y >> l}; }

  /// Fills every level from `image` (CV_8UC1 or CV_32FC1): the level-0 region of `size`
  /// (rounded up to a multiple of 2^(levels-1), at most capacity()) starting at `top_left`
  /// snapped down to a multiple of 2^(levels-1). Returns false (filling nothing) for an empty
  /// image, another type, or a region larger than the capacity.
  bool build(const cv::Mat& image, cv::Point top_left, cv::Size size) {
    if (buffers_.empty() || image.empty() || image.channels() != 1 ||
        (image.depth() != CV_8U && image.depth() != CV_32F)) {
      return false;
    }
    const int block = 1 << (levels() - 1);
    size.width = (std::max(size.width, 1) + block - 1) / block * block;
    size.height = (std::max(size.height, 1) + block - 1) / block * block;
    if (size.width > capacity().width || size.height > capacity().height) return false;
    const auto snap = [block](int v) { return v >= 0 ? v / block * block : -((-v + block - 1) / block * block); };
    origin_ = {snap(top_left.x), snap(top_left.y)};
    for (int l = 0; l < levels(); ++l) {
      levels_[std::size_t(l)] = buffers_[std::size_t(l)](cv::Rect(0, 0, size.width >> l, size.height >> l));
    }
    cv::Mat& base = levels_.front();
    const bool inside = origin_.x >= 0 && origin_.y >= 0 && origin_.x + base.cols <= image.cols &&
                        origin_.y + base.rows <= image.rows;
    if (inside) {
      // The common case: a straight conversion of the region, no border handling.
      image(cv::Rect(origin_.x, origin_.y, base.cols, base.rows)).convertTo(base, CV_32F);
    } else {
      fill_with_border(image, base);
    }
    for (int l = 1; l < levels(); ++l) reduce(levels_[std::size_t(l - 1)], levels_[std::size_t(l)]);
    return true;
  }

 private:
  // Copies the region into `base`, repeating the image's border where the region leaves it.
  void fill_with_border(const cv::Mat& image, cv::Mat& base) const {
    for (int r = 0; r < base.rows; ++r) {
      const int y = std::clamp(origin_.y + r, 0, image.rows - 1);
      float* out = base.ptr<float>(r);
      if (image.depth() == CV_8U) {
        const unsigned char* in = image.ptr<unsigned char>(y);
        for (int c = 0; c < base.cols; ++c) out[c] = float(in[std::clamp(origin_.x + c, 0, image.cols - 1)]);
      } else {
        const float* in = image.ptr<float>(y);
        for (int c = 0; c < base.cols; ++c) out[c] = in[std::clamp(origin_.x + c, 0, image.cols - 1)];
      }
    }
  }

  // One pyramid step (the 5-tap binomial filter, even samples kept) from `in` into `out` of size
  // ((in + 1) / 2), borders replicated, through the preallocated row buffer: vertically first,
  // at the even rows only (contiguous, vectorised), then horizontally at the even columns of
  // those rows, so that the scalar, strided pass runs over half the rows.
  void reduce(const cv::Mat& in, cv::Mat& out) {
    cv::Mat& rows = row_buffer_;
    const int w = in.cols, h = in.rows, ow = out.cols, oh = out.rows;
    for (int r = 0; r < oh; ++r) {
      const int y = 2 * r;
      const float* m2 = in.ptr<float>(std::clamp(y - 2, 0, h - 1));
      const float* m1 = in.ptr<float>(std::clamp(y - 1, 0, h - 1));
      const float* c0 = in.ptr<float>(y);
      const float* p1 = in.ptr<float>(std::clamp(y + 1, 0, h - 1));
      const float* p2 = in.ptr<float>(std::clamp(y + 2, 0, h - 1));
      float* dst = rows.ptr<float>(r);
      for (int c = 0; c < w; ++c) dst[c] = (m2[c] + p2[c] + 4.0f * (m1[c] + p1[c]) + 6.0f * c0[c]) * (1.0f / 16.0f);
    }
    // Horizontally at the even columns: interior columns without clamping.
    const int interior_end = std::max(1, std::min(ow, (w - 3) / 2 + 1));
    for (int r = 0; r < oh; ++r) {
      const float* src = rows.ptr<float>(r);
      float* dst = out.ptr<float>(r);
      const auto clamped = [&](int c) {
        const int x = 2 * c;
        const auto at = [&](int dx) { return src[std::clamp(x + dx, 0, w - 1)]; };
        dst[c] = (at(-2) + at(2) + 4.0f * (at(-1) + at(1)) + 6.0f * at(0)) * (1.0f / 16.0f);
      };
      clamped(0);
      for (int c = 1; c < interior_end; ++c) {
        const float* p = src + 2 * c;
        dst[c] = (p[-2] + p[2] + 4.0f * (p[-1] + p[1]) + 6.0f * p[0]) * (1.0f / 16.0f);
      }
      for (int c = interior_end; c < ow; ++c) clamped(c);
    }
  }

  std::vector<cv::Mat> buffers_;  // allocated once, at capacity
  std::vector<cv::Mat> levels_;   // views of the region in use
  cv::Mat row_buffer_;
  cv::Point origin_{0, 0};
};

}  // namespace activesense::vision
