// The zoom lens table (geometry/zoom_lens_file.hpp): only ParseError leaves
// load_lens_calibration(); a table that loads has at least two rows with positions and focal
// lengths strictly increasing, an image size in [1, max_lens_image_px], and finite intrinsics
// with positive focal lengths and noise, and a finite distortion, at every position between its
// ends; a corner pixel the distortion undistorts distorts back to itself.
#include <cmath>
#include <optional>

#include "activesense/geometry/zoom_lens_file.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace as = activesense;
  const std::string file = as::fuzz::write_input("lens.yml", data, size);
  std::optional<as::geometry::ZoomLensModel<double>> lens;
  if (!as::fuzz::loads([&] { lens.emplace(as::geometry::load_lens_calibration(file)); })) return 0;
  ACTIVESENSE_FUZZ_REQUIRE(lens->width() >= 1 && lens->width() <= as::geometry::max_lens_image_px);
  ACTIVESENSE_FUZZ_REQUIRE(lens->height() >= 1 && lens->height() <= as::geometry::max_lens_image_px);
  const auto rows = lens->table();
  ACTIVESENSE_FUZZ_REQUIRE(rows.size() >= 2);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ACTIVESENSE_FUZZ_REQUIRE(rows[i - 1].motor_position < rows[i].motor_position);
    ACTIVESENSE_FUZZ_REQUIRE(rows[i - 1].fx < rows[i].fx);
  }
  for (int k = 0; k <= 8; ++k) {
    const double position = lens->min_position() + (lens->max_position() - lens->min_position()) * k / 8.0;
    const auto intrinsics = lens->intrinsics(position);
    ACTIVESENSE_FUZZ_REQUIRE(intrinsics.fx > 0 && std::isfinite(intrinsics.fx));
    ACTIVESENSE_FUZZ_REQUIRE(intrinsics.fy > 0 && std::isfinite(intrinsics.fy));
    ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(intrinsics.cx) && std::isfinite(intrinsics.cy));
    ACTIVESENSE_FUZZ_REQUIRE(lens->sigma_px(position) > 0 && std::isfinite(lens->sigma_px(position)));
    const auto distortion = lens->distortion(position);
    for (const double c : distortion.coefficients()) ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(c));
    const Eigen::Vector2d corner(-0.5, -0.5);
    if (const auto pinhole = distortion.undistort_pixel(intrinsics, corner)) {
      const Eigen::Vector2d back = distortion.distort_pixel(intrinsics, *pinhole);
      // Newton's tolerance (1e-9 in normalised units, as pixels at this focal length) with room,
      // and the rounding of a far principal point.
      const double scale = 1.0 + intrinsics.fx + intrinsics.fy + std::abs(intrinsics.cx) + std::abs(intrinsics.cy);
      ACTIVESENSE_FUZZ_REQUIRE((back - corner).norm() <= 1e-6 * scale);
    }
  }
  return 0;
}
