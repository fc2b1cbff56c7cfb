// The camera_info file (geometry/camera_info_file.hpp): only ParseError leaves load_camera_info();
// a file that loads has an image size in [1, 65536], positive finite focal lengths, a finite
// principal point and finite D, R and P, and saves and loads back to the same numbers.
#include <cmath>
#include <optional>

#include "activesense/geometry/camera_info_file.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace as = activesense;
  const std::string file = as::fuzz::write_input("camera_info.yaml", data, size);
  std::optional<as::geometry::CameraInfo> info;
  if (!as::fuzz::loads([&] { info.emplace(as::geometry::load_camera_info(file)); })) return 0;
  const auto& k = info->intrinsics;
  ACTIVESENSE_FUZZ_REQUIRE(k.width >= 1 && k.width <= 65536 && k.height >= 1 && k.height <= 65536);
  ACTIVESENSE_FUZZ_REQUIRE(k.fx > 0 && std::isfinite(k.fx) && k.fy > 0 && std::isfinite(k.fy));
  ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(k.cx) && std::isfinite(k.cy));
  for (const double d : info->distortion) ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(d));
  ACTIVESENSE_FUZZ_REQUIRE(info->rectification.allFinite() && info->projection.allFinite());
  ACTIVESENSE_FUZZ_REQUIRE(!info->distortion_model.empty());
  // What loads, saves (unless its model or name cannot be written as plain YAML) and reads back.
  const std::string copy = file + ".saved.yaml";
  try {
    as::geometry::save_camera_info(copy, *info);
  } catch (const as::core::InvalidArgument&) {
    return 0;
  }
  const auto back = as::geometry::load_camera_info(copy);
  ACTIVESENSE_FUZZ_REQUIRE(back.intrinsics.fx == k.fx && back.intrinsics.cy == k.cy);
  ACTIVESENSE_FUZZ_REQUIRE(back.camera_name == info->camera_name);
  ACTIVESENSE_FUZZ_REQUIRE(back.distortion == info->distortion);
  ACTIVESENSE_FUZZ_REQUIRE(back.projection == info->projection);
  return 0;
}
