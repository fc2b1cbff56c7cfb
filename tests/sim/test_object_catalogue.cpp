// The world's objects (issue #19, item 8): distinct classes, shapes, labels and grippable poses,
// each with the effect it is made for: the can's outline hardly changes with its rotation, the
// flask's label has little texture and it looks alike after a half turn, and a classifier trained
// on their turntable views tells them apart.
#include <catch2/catch.hpp>

#include <set>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/sim/object_catalogue.hpp"
#include "activesense/sim/turntable_training.hpp"

namespace as = activesense;

namespace {

// One view per `step_deg` of `object` at the turntable's first place, gain 1, without pixel
// noise; in `world`'s light.
std::vector<as::classify::TrainingView> views_of(const as::sim::ObjectParameters& object, int step_deg,
                                                 as::sim::WorldParameters world = {}) {
  as::sim::TurntableTraining t;
  t.step_deg = step_deg;
  t.table_yaws_deg = {0.0};
  t.gains = {1.0};
  t.objects = {object};
  world.render.noise_sd = 0.0;
  return as::sim::turntable_views(world, t);
}

// The object's texture: the standard deviation of its pixels less their 4 px surroundings' mean
// (the shading's slow change taken out), inside the mask shrunk by 6 px (no outline); and the
// mask's widest row (its outline's width).
struct ViewFigures {
  double texture_sd = 0.0;
  int width_px = 0;
};
ViewFigures figures(const as::classify::TrainingView& v) {
  cv::Mat image, smooth, detail, inner;
  v.image.convertTo(image, CV_32F);
  cv::GaussianBlur(image, smooth, cv::Size(0, 0), 4.0);
  detail = image - smooth;
  cv::erode(v.mask, inner, cv::Mat(), cv::Point(-1, -1), 6);
  cv::Scalar mean, sd;
  cv::meanStdDev(detail, mean, sd, inner);
  int width = 0;
  for (int y = 0; y < v.mask.rows; ++y) width = std::max(width, cv::countNonZero(v.mask.row(y)));
  return {sd[0], width};
}

}  // namespace

TEST_CASE("object catalogue: three objects with distinct names and classes, each valid, the bottle the default") {
  const auto objects = as::sim::object_catalogue();
  REQUIRE(objects.size() == 3);
  std::set<int> classes;
  std::set<std::string> names;
  for (const auto& o : objects) {
    CHECK_NOTHROW(o.validate());
    classes.insert(o.object_class);
    names.insert(o.name);
    CHECK(as::sim::object_named(o.name).object_class == o.object_class);
  }
  CHECK(classes.size() == 3);
  CHECK(names.size() == 3);
  CHECK(as::sim::object_names() == std::vector<std::string>{"bottle", "can", "flask"});
  const as::sim::ObjectParameters standard;
  CHECK(objects[0].name == standard.name);
  CHECK(objects[0].object_class == standard.object_class);
  CHECK(objects[0].semi_axis_x_m == standard.semi_axis_x_m);
  CHECK(objects[0].grip_poses_rad == standard.grip_poses_rad);
  // Each its own grippable poses: the can across its narrower y axis, the others across x.
  CHECK(as::sim::can().grip_poses_rad != as::sim::bottle().grip_poses_rad);
  CHECK(as::sim::can().semi_axis_y_m < as::sim::can().semi_axis_x_m);
  CHECK(as::sim::flask().grip_acceptance_rad < as::sim::bottle().grip_acceptance_rad);
}

TEST_CASE("object catalogue: an unknown name is refused with the known ones and bad parameters are refused") {
  CHECK_THROWS_WITH(as::sim::object_named("cup"), Catch::Contains("cup") && Catch::Contains("bottle, can, flask"));
  auto o = as::sim::can();
  o.symmetry = 0;
  CHECK_THROWS_AS(o.validate(), as::core::InvalidArgument);
  o = as::sim::can();
  o.object_class = -1;
  CHECK_THROWS_AS(o.validate(), as::core::InvalidArgument);
  // Two objects of one class on the turntable: the classifier could not tell them apart.
  as::sim::TurntableTraining t;
  t.objects = {as::sim::bottle(), as::sim::bottle()};
  t.objects[1].name = "other bottle";
  CHECK_THROWS_AS(t.validate(), as::core::InvalidArgument);
}

TEST_CASE("object catalogue: the can's outline hardly changes with its rotation, the flask's does, the flask has "
          "little texture and looks alike after a half turn") {
  const auto widths = [](const std::vector<as::classify::TrainingView>& views) {
    std::pair<int, int> range{1 << 20, 0};
    for (const auto& v : views) {
      range.first = std::min(range.first, figures(v).width_px);
      range.second = std::max(range.second, figures(v).width_px);
    }
    return range;
  };
  const auto bottle = views_of(as::sim::bottle(), 30), can = views_of(as::sim::can(), 30),
             flask = views_of(as::sim::flask(), 30);
  REQUIRE(flask.size() == 12);
  // Outline: the can's 7.0 to 7.6 cm (9 %), the flask's 5.6 to 10 cm (79 %) at 1000 px and 1 m.
  const auto [can_low, can_high] = widths(can);
  const auto [flask_low, flask_high] = widths(flask);
  CHECK(can_high - can_low <= 0.12 * can_low);
  CHECK(flask_high - flask_low >= 0.6 * flask_low);
  // Texture: the bottle's print against the flask's plain label (grey levels +-3, shading aside).
  for (std::size_t i = 0; i < flask.size(); ++i) {
    INFO("pose " << 30 * i << " deg");
    CHECK(figures(flask[i]).texture_sd < 0.5 * figures(bottle[i]).texture_sd);
    CHECK(figures(can[i]).texture_sd > 2.0 * figures(flask[i]).texture_sd);
  }
  // A half turn in a headlight (the light turning with the camera round the table): the flask's
  // view is the same, the bottle's another view. In the room's light the shading still differs.
  const auto mean_difference = [](const std::vector<as::classify::TrainingView>& v, std::size_t a, std::size_t b) {
    cv::Mat mask, difference;
    cv::bitwise_and(v[a].mask, v[b].mask, mask);
    cv::absdiff(v[a].image, v[b].image, difference);
    return cv::mean(difference, mask)[0];
  };
  as::sim::WorldParameters headlight;
  headlight.lighting = as::sim::LightingParameters::headlight();
  const auto bottle_lit = views_of(as::sim::bottle(), 30, headlight), flask_lit = views_of(as::sim::flask(), 30, headlight);
  for (std::size_t i = 0; i < 6; ++i) {
    INFO("pose " << 30 * i << " deg against " << 30 * i + 180);
    CHECK(mean_difference(flask_lit, i, i + 6) < 1.0);  // the grey levels' rounding and the texels' sampling
    CHECK(mean_difference(bottle_lit, i, i + 6) > 12.0);
  }
}

TEST_CASE("object catalogue: a classifier trained on the catalogue's turntable views tells the class of views from "
          "another corner of the room") {
  // Every 15 degrees at two turns of the table (at 30 degrees the bottle half-way between two
  // trained poses was taken for the flask in 3 to 6 of 288 views from the other corner; at 15,
  // and with the programs' training, in none). Not perfect: at the training's place with the
  // table turned to 120 degrees the flask seen narrow side on (pose 270) is taken for the bottle.
  as::sim::TurntableTraining t;
  t.step_deg = 15;
  t.table_yaws_deg = {0.0, 240.0};
  t.gains = {1.0};
  t.objects = as::sim::object_catalogue();
  const auto training = as::sim::turntable_views(as::sim::WorldParameters{}, t);
  REQUIRE(training.size() == 3 * 24 * 2);
  as::classify::WaveletPoseClassifier classifier;
  classifier.train(training);
  CHECK(classifier.classes() == std::vector<int>{1, 2, 3});
  t.place_m = {-2.0, 1.5};  // another corner of the room: other lamps, window and background
  t.table_yaws_deg = {60.0};
  t.step_deg = 45;
  int total = 0;
  for (const auto& v : as::sim::turntable_views(as::sim::WorldParameters{}, t)) {
    const auto c = classifier.classify(v.image);
    REQUIRE(c.ok());
    INFO("class " << v.object_class << " pose " << as::core::rad_to_deg(v.pose_rad) << " classified as class "
                  << c.best().object_class);
    CHECK(c.best().object_class == v.object_class);
    ++total;
  }
  CHECK(total == 24);
}
