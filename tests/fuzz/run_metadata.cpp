// A recorded run's metadata.yml (adapters/replay/run_format.hpp): only ParseError leaves
// read_metadata(); what loads builds every head ReplayHead builds and holds lens tables with
// focal lengths increasing and image sizes in range.
#include <cmath>
#include <filesystem>

#include "activesense/replay/run_format.hpp"
#include "activesense/geometry/zoom_lens_file.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace as = activesense;
  const std::string file = as::fuzz::write_input("metadata.yml", data, size);
  as::replay::RunMetadata metadata;
  if (!as::fuzz::loads([&] { metadata = as::replay::read_metadata(file); })) return 0;
  for (const auto& [name, lens] : metadata.lenses) {
    ACTIVESENSE_FUZZ_REQUIRE(!name.empty());
    ACTIVESENSE_FUZZ_REQUIRE(lens.width() >= 1 && lens.width() <= as::geometry::max_lens_image_px);
    const auto rows = lens.table();
    for (std::size_t i = 1; i < rows.size(); ++i) ACTIVESENSE_FUZZ_REQUIRE(rows[i - 1].fx < rows[i].fx);
  }
  for (const auto& [name, head] : metadata.heads) {
    ACTIVESENSE_FUZZ_REQUIRE(!name.empty());
    try {
      as::geometry::StereoHead<double> built(head.baseline_m, head.limits, head.mount_left, head.mount_right);
      ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(built.baseline_m()));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "a head read_metadata accepted does not build: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
