#include "activesense/geometry/zoom_lens_file.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

using activesense::core::ParseError;
using activesense::geometry::load_lens_calibration;
using activesense::geometry::save_lens_calibration;
using activesense::geometry::ZoomLensModel;

namespace {

std::string temporary(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("activesense_lens_" + name)).string();
}

void write_text(const std::string& file, const std::string& text) { std::ofstream(file) << text; }

}  // namespace

TEST_CASE("Lens calibration files round-trip exactly, in YAML and JSON", "[geometry][lens]") {
  const std::vector<activesense::geometry::ZoomCalibrationPoint<double>> rows{
      {0, 500.5, 501.25, 320.125, 240.5, 0.5}, {120, 900.0, 901.0, 322.0, 238.0, 0.6}, {400, 2400.0, 2398.0, 325.5, 236.0, 0.9}};
  const ZoomLensModel<double> lens(rows, 640, 480);
  for (const char* extension : {".yml", ".json"}) {
    const std::string file = temporary(std::string("roundtrip") + extension);
    save_lens_calibration(file, lens);
    const ZoomLensModel<double> loaded = load_lens_calibration(file);
    CHECK(loaded.width() == 640);
    CHECK(loaded.height() == 480);
    const auto table = loaded.table();
    REQUIRE(table.size() == rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      CHECK(table[i].motor_position == rows[i].motor_position);
      CHECK(table[i].fx == rows[i].fx);
      CHECK(table[i].fy == rows[i].fy);
      CHECK(table[i].cx == rows[i].cx);
      CHECK(table[i].cy == rows[i].cy);
      CHECK(table[i].sigma_px == rows[i].sigma_px);
    }
    std::remove(file.c_str());
  }
}

TEST_CASE("Lens calibration files: missing, foreign, malformed and impossible tables fail clearly",
          "[geometry][lens]") {
  CHECK_THROWS_AS(load_lens_calibration(temporary("does_not_exist.yml")), ParseError);
  const std::string file = temporary("bad.yml");
  write_text(file, "%YAML:1.0\nformat: something-else\n");
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("not an activesense-lens file"));
  write_text(file, "%YAML:1.0\nformat: activesense-lens\nformat_version: 1\nwidth: 640\nheight: 480\n");
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("'table_position_fx_fy_cx_cy_sigma' is missing"));
  write_text(file,
             "%YAML:1.0\nformat: activesense-lens\nformat_version: 1\nwidth: 640\nheight: 480\n"
             "table_position_fx_fy_cx_cy_sigma: !!opencv-matrix\n  rows: 2\n  cols: 6\n  dt: d\n"
             "  data: [0, 900, 900, 320, 240, 0.5, 100, 500, 500, 320, 240, 0.5]\n");
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("must increase strictly"));
  write_text(file, "%YAML:1.0\nformat: activesense-lens\nformat_version: 1\n[[[ not yaml");
  CHECK_THROWS_AS(load_lens_calibration(file), ParseError);
  std::remove(file.c_str());
}

TEST_CASE("Lens calibration files: hostile headers are refused before allocation or conversion",
          "[geometry][lens]") {
  const std::string file = temporary("hostile.yml");
  const std::string head = "%YAML:1.0\nformat: activesense-lens\nformat_version: 1\n";
  const std::string table = "table_position_fx_fy_cx_cy_sigma: !!opencv-matrix\n  rows: 2\n  cols: 6\n  dt: d\n"
                            "  data: [0, 500, 500, 320, 240, 0.5, 100, 900, 900, 320, 240, 0.5]\n";
  write_text(file, head + "width: 640\nheight: 480\n" + table);
  CHECK(load_lens_calibration(file).width() == 640);
  // 100000 x 6 declared with 12 numbers: refused before OpenCV allocates it.
  write_text(file, head + "width: 640\nheight: 480\n"
                   "table_position_fx_fy_cx_cy_sigma: !!opencv-matrix\n  rows: 100000000\n  cols: 6\n  dt: d\n"
                   "  data: [0, 500, 500, 320, 240, 0.5, 100, 900, 900, 320, 240, 0.5]\n");
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("declares 600000000 elements"));
  // A directive after the document marker: OpenCV 4.6's parser never returned (fuzzing).
  write_text(file, "%YAML:1.0\n---%YAML:1.0\n\nfo---\nforrma");
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("'format' is missing"));
  write_text(file, "%YAML:1.0\n--- # a comment\n" + head.substr(10) + "width: 640\nheight: 480\n" + table);
  CHECK(load_lens_calibration(file).width() == 640);
  write_text(file, head + "width: 640\nheight: 480\n"
                   "table_position_fx_fy_cx_cy_sigma: !!opencv-matrix\n  rows: 3\n  cols: 6\n  dt: d\n"
                   "  data: [0, 500, 500, 320, 240, 0.5, 100, 900, 900, 320, 240, 0.5]\n");
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("its data holds 12"));
  write_text(file, head + "width: 1e20\nheight: 480\n" + table);
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("'width' must be a finite number in [1, 65536]"));
  write_text(file, head + "width: 640.5\nheight: 480\n" + table);
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("'width' must be an integer"));
  write_text(file, head + "width: 640\nheight: 480\n" +
                   std::string("table_position_fx_fy_cx_cy_sigma: !!opencv-matrix\n  rows: 2\n  cols: 6\n  dt: f\n"
                               "  data: [0, 500, 500, 320, 240, 0.5, 100, 900, 900, 320, 240, 0.5]\n"));
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("type 'd'"));
  std::remove(file.c_str());
}

TEST_CASE("Lens calibration files keep the distortion row for row, and files without it read as none",
          "[geometry][lens]") {
  std::vector<activesense::geometry::ZoomCalibrationPoint<double>> rows{
      {0, 500.5, 501.25, 320.125, 240.5, 0.5}, {120, 900.0, 901.0, 322.0, 238.0, 0.6}, {400, 2400.0, 2398.0, 325.5, 236.0, 0.9}};
  const ZoomLensModel<double> pinhole(rows, 640, 480);
  rows[0].distortion = {-0.28, 0.09, 0.0012, -0.0007, -0.012};
  rows[1].distortion = {-0.1, 0.02, 0.0, 0.0, 0.0};
  const ZoomLensModel<double> lens(rows, 640, 480);
  CHECK(lens.has_distortion());
  CHECK_FALSE(pinhole.has_distortion());
  const std::string file = temporary("distortion.yml");
  save_lens_calibration(file, lens);
  const auto back = load_lens_calibration(file);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CHECK(back.table()[i].distortion.coefficients() == rows[i].distortion.coefficients());
  }
  // A table without distortion is written as before (no key) and reads as none.
  save_lens_calibration(file, pinhole);
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("distortion") == std::string::npos);
  CHECK_FALSE(load_lens_calibration(file).has_distortion());
  // A distortion matrix whose rows are not the table's, or that holds a non-number, is refused.
  const std::string head = "format: activesense-lens\nformat_version: 1\nwidth: 640\nheight: 480\n"
                           "table_position_fx_fy_cx_cy_sigma: {rows: 2, cols: 6, dt: d, data: [0, 500, 500, 320, 240, 0.5, "
                           "100, 900, 900, 320, 240, 0.5]}\n";
  write_text(file, head + "distortion_k1_k2_p1_p2_k3: {rows: 1, cols: 5, dt: d, data: [-0.1, 0, 0, 0, 0]}\n");
  CHECK_THROWS_WITH(load_lens_calibration(file), Catch::Contains("must have one row per row"));
  write_text(file, head + "distortion_k1_k2_p1_p2_k3: {rows: 2, cols: 4, dt: d, data: [-0.1, 0, 0, 0, 0, 0, 0, 0]}\n");
  CHECK_THROWS_AS(load_lens_calibration(file), ParseError);
  write_text(file, head + "distortion_k1_k2_p1_p2_k3: {rows: 2, cols: 5, dt: d, data: [-0.1, 0, 0, 0, 0, nan, 0, 0, 0, 0]}\n");
  CHECK_THROWS_AS(load_lens_calibration(file), ParseError);
  write_text(file, head + "distortion_k1_k2_p1_p2_k3: {rows: 2, cols: 5, dt: d, data: [-0.1, 0, 0, 0, 0, -0.05, 0, 0, 0, 0]}\n");
  const auto read = load_lens_calibration(file);
  CHECK(read.distortion(0.0).k1 == -0.1);
  CHECK(read.distortion(50.0).k1 == Approx(-0.075));  // two rows: the interpolation is linear
  std::remove(file.c_str());
}
