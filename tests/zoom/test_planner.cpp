#include "activesense/zoom/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/LU>
#include <catch2/catch.hpp>

#include "activesense/geometry/projection.hpp"
#include "support/zoom_scene.hpp"

using activesense::test::ZoomScene;
using activesense::zoom::ZoomPlannerParameters;
using activesense::zoom::ZoomStatus;

namespace {
const Eigen::Vector3d far_target(3.0, 0.1, -0.3);
}

TEST_CASE("planner: a certain target gets the longest focal lengths, an uncertain one wide angle", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  const auto certain = planner.plan(scene.input(far_target, 1e-5));
  REQUIRE(certain.status == ZoomStatus::ok);
  CHECK(certain.left_position == Approx(1000.0));
  CHECK(certain.right_position == Approx(1000.0));
  CHECK(certain.visibility.both > 0.999);
  const auto lost = planner.plan(scene.input(far_target, 2.0));
  REQUIRE(lost.ok());
  CHECK(lost.left_position == Approx(0.0).margin(1.0));
  CHECK(lost.right_position == Approx(0.0).margin(1.0));
}

TEST_CASE("planner: the choice moves monotonically with the uncertainty", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  double previous = std::numeric_limits<double>::infinity();
  int distinct = 0;
  for (double sigma = 0.001; sigma < 2.0; sigma *= 1.25) {
    const auto d = planner.plan(scene.input(far_target, sigma));
    REQUIRE(d.ok());
    INFO("sd " << sigma << " m: left " << d.left_position << ", right " << d.right_position << ", w1 "
               << d.visibility.both);
    REQUIRE(d.left_position <= previous + 1e-6);
    distinct += d.left_position < previous - 1.0;
    previous = d.left_position;
  }
  CHECK(distinct >= 5);  // it does move, through several levels
}

TEST_CASE("planner: the same choice in metres and in millimetres", "[zoom][planner]") {
  const ZoomScene metres(1.0), millimetres(1000.0);
  for (double sigma : {0.002, 0.02, 0.08, 0.3}) {
    const auto a = metres.planner().plan(metres.input(far_target, sigma));
    const auto b = millimetres.planner().plan(millimetres.input(far_target, sigma));
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK(a.left_position == Approx(b.left_position).margin(1e-6));
    CHECK(a.right_position == Approx(b.right_position).margin(1e-6));
  }
}

TEST_CASE("planner: with a pending classification the left zoom stays within the tolerance", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  for (double preferred : {150.0, 400.0, 777.0}) {
    for (double sigma : {0.001, 0.01, 0.05}) {
      auto in = scene.input(far_target, sigma);
      in.classifier = {true, preferred, 10.0, 1000.0};
      const auto d = planner.plan(in);
      REQUIRE(d.ok());
      CHECK(std::abs(d.left_position - preferred) <= 10.0 + 1e-9);
      // The right camera still zooms for tracking.
      in.classifier.pending = false;
      CHECK(d.right_position == Approx(planner.plan(in).right_position).margin(40.0));
    }
  }
}

TEST_CASE("planner: reachable steps, shared zoom, and the safety margins", "[zoom][planner]") {
  const ZoomScene scene;
  ZoomPlannerParameters<double> p;
  p.max_position_step = 50.0;
  auto in = scene.input(far_target, 1e-5, Eigen::Vector3d::Zero(), 300.0);
  const auto stepped = scene.planner(p).plan(in);
  REQUIRE(stepped.ok());
  CHECK(stepped.left_position == Approx(350.0));
  CHECK(stepped.right_position == Approx(350.0));

  p = {};
  p.shared_zoom = true;
  const auto shared = scene.planner(p).plan(scene.input(far_target, 0.03));
  REQUIRE(shared.ok());
  CHECK(shared.left_position == shared.right_position);

  // Inflating the covariance for visibility, or a floor on w1, zooms in less.
  const auto plain = scene.planner().plan(scene.input(far_target, 0.03));
  p = {};
  p.covariance_inflation = 2.0;
  const auto inflated = scene.planner(p).plan(scene.input(far_target, 0.03));
  p = {};
  p.min_visibility = 0.9999;
  const auto floored = scene.planner(p).plan(scene.input(far_target, 0.03));
  INFO("plain " << plain.left_position << " (w1 " << plain.visibility.both << "), inflated " << inflated.left_position
                << ", floored " << floored.left_position << " (w1 " << floored.visibility.both << ")");
  CHECK(inflated.left_position < plain.left_position - 1.0);
  CHECK(floored.left_position < plain.left_position - 1.0);
  CHECK(floored.visibility.both >= 0.9999);
}

TEST_CASE("planner: the input's reach and largest focal lengths bound the choice, and the bound is named", "[zoom][planner]") {
  using activesense::zoom::ZoomBound;
  const ZoomScene scene;
  const auto planner = scene.planner();
  // A certain target: eq. (5) alone goes to the longest focal lengths (the lens's own end, not a bound).
  auto in = scene.input(far_target, 1e-5, Eigen::Vector3d::Zero(), 300.0);
  const auto free = planner.plan(in);
  REQUIRE(free.status == ZoomStatus::ok);
  CHECK(free.left_position == Approx(1000.0));
  CHECK(free.bound == ZoomBound::none);
  // 40 units before the next frame (a lens of 400 units/s at 10 Hz): 340.
  in.left_reach = in.right_reach = 40.0;
  const auto reached = planner.plan(in);
  REQUIRE(reached.ok());
  CHECK(reached.left_position == Approx(340.0));
  CHECK(reached.right_position == Approx(340.0));
  CHECK(reached.bound == ZoomBound::reach);
  // A largest focal length inside the reach: the lens stops there.
  const auto& lens = planner.lens(activesense::geometry::Side::right);
  in.max_right_focal_px = lens.intrinsics(320.0).fx;
  const auto capped = planner.plan(in);
  REQUIRE(capped.ok());
  CHECK(capped.right_position == Approx(320.0).margin(1e-6));
  CHECK(capped.left_position == Approx(340.0));
  CHECK(capped.bound == ZoomBound::texture);
  // A largest focal length below everything reachable: sent straight there (the lens comes
  // down at full speed).
  in.max_right_focal_px = lens.intrinsics(100.0).fx;
  const auto down = planner.plan(in);
  REQUIRE(down.ok());
  CHECK(down.right_position == Approx(100.0).margin(1e-6));
  CHECK(down.bound == ZoomBound::texture);
}

TEST_CASE("planner: eq. (16) sends the left lens to a classifier level out of reach", "[zoom][planner]") {
  using activesense::zoom::ZoomBound;
  const ZoomScene scene;
  const auto planner = scene.planner();
  for (double sigma : {1e-4, 0.01, 0.05}) {
    auto in = scene.input(far_target, sigma, Eigen::Vector3d::Zero(), 500.0);
    in.left_reach = in.right_reach = 16.0;
    // Above and below the reach: the left lens is sent to the classifier's level (it moves
    // there at full speed), the right one planned for tracking within its reach.
    for (const double preferred : {900.0, 100.0}) {
      INFO("sd " << sigma << " m, preferred " << preferred);
      in.classifier = {true, preferred, 2.0, 1000.0};
      const auto d = planner.plan(in);
      REQUIRE(d.ok());
      CHECK(d.left_position == preferred);
      CHECK(d.bound == ZoomBound::classifier);
      CHECK(std::abs(d.right_position - 500.0) <= 16.0 + 1e-9);
      // In reach: within the tolerance of the preferred level itself.
      in.classifier.preferred_left_position = 505.0;
      const auto near = planner.plan(in);
      REQUIRE(near.ok());
      CHECK(std::abs(near.left_position - 505.0) <= 2.0 + 1e-9);
    }
  }
  // Where eq. (5) alone would zoom elsewhere, the bound says w_c decided.
  auto in = scene.input(far_target, 1e-5, Eigen::Vector3d::Zero(), 500.0);
  in.classifier = {true, 300.0, 2.0, 1000.0};
  const auto d = planner.plan(in);
  REQUIRE(d.ok());
  CHECK(d.bound == ZoomBound::classifier);
}

TEST_CASE("planner: a reach or a largest focal length that is NaN or not positive is invalid input", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  auto in = scene.input(far_target, 0.01);
  in.left_reach = std::numeric_limits<double>::quiet_NaN();
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  in = scene.input(far_target, 0.01);
  in.right_reach = -1.0;
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  in = scene.input(far_target, 0.01);
  in.max_left_focal_px = 0.0;
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  in = scene.input(far_target, 0.01);
  in.max_right_focal_px = std::numeric_limits<double>::quiet_NaN();
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  // A zero reach is valid: the lenses stay.
  in = scene.input(far_target, 0.01, Eigen::Vector3d::Zero(), 400.0);
  in.left_reach = in.right_reach = 0.0;
  const auto stay = planner.plan(in);
  REQUIRE(stay.ok());
  CHECK(stay.left_position == 400.0);
  CHECK(stay.right_position == 400.0);
}

namespace {

// An input whose four visibility probabilities are known exactly: the target in the head's
// horizontal plane (tilt 0), where a horizontal displacement moves only the u coordinates of both
// cameras and a vertical one only the v coordinates (to first order, which is the planner's
// model). With the position covariance sd_h^2 h h^T + sd_v^2 z z^T (plus an isotropic 1e-7 m sd
// that only makes it positive definite), (uL, uR) and (vL, vR) are independent, and each pair is
// the image of one standard normal scalar t plus the pixel noise: given t, camera i's coordinate
// is normal with sd sigma_px about c_i + a_i t. So, per pair,
//   P(both inside) = int phi(t) P(first inside | t) P(second inside | t) dt  (Simpson, below),
//   P(one inside)  = Phi((hi - c) / s) - Phi((lo - c) / s),  s^2 = a^2 + sigma_px^2  (closed form),
// and the four cases follow: both = Pu(both) Pv(both), left only = P(left) - both, right only =
// P(right) - both, none = the rest. Fixating beyond the target puts it right of centre in the
// left image and left of centre in the right one (disparity), so that zooming in loses it in
// each camera at a different t, and the lateral offsets make the two cameras differ.
//
// The head is the tests' (baseline 0.3 m); the lenses are its 10x zoom (fx 500 to 5000 px) with a
// pixel noise that grows with the zoom (0.3 px wide, 0.9 px at 10x), so that the two cameras'
// noise differs whenever their zooms do, and a principal point off the image centre, so that the
// target's v is not centred in the window (where the sign of corr(vL, vR) would not matter).
struct FourCaseScene {
  ZoomScene scene;
  activesense::geometry::ZoomLensModeld lens = [] {
    std::vector<activesense::geometry::ZoomCalibrationPoint<double>> rows;
    for (int i = 0; i <= 10; ++i) {
      const double fx = 500.0 * std::pow(10.0, i / 10.0);
      rows.push_back({100.0 * i, fx, fx, 326.0, 205.0, 0.3 + 0.06 * i});
    }
    return activesense::geometry::ZoomLensModeld(rows, 640, 480);
  }();
  Eigen::Vector3d target{2.2, -0.05, 0.0};
  Eigen::Vector3d gaze{3.0, 0.1, 0.0};
  Eigen::Vector3d horizontal = Eigen::Vector3d(0.2, 1.0, 0.0).normalized();
  Eigen::Vector3d vertical = Eigen::Vector3d::UnitZ();
  double sd_horizontal_m = 0.15, sd_vertical_m = 0.05;

  activesense::zoom::ZoomPlanningInput<double> input() const {
    activesense::zoom::ZoomPlanningInput<double> in;
    in.position = target;
    in.position_covariance = sd_horizontal_m * sd_horizontal_m * horizontal * horizontal.transpose() +
                             sd_vertical_m * sd_vertical_m * vertical * vertical.transpose() +
                             Eigen::Matrix3d::Identity() * 1e-14;
    in.joints = scene.head.fixate(gaze).joints;
    return in;
  }

  activesense::zoom::ZoomPlanner<double> planner(ZoomPlannerParameters<double> p) const {
    return activesense::zoom::ZoomPlanner<double>(scene.head, lens, lens, p);
  }
};

struct BruteForce {
  activesense::zoom::Visibility<double> visibility;
  activesense::zoom::CaseGains<double> gains;
};

// The weights and gains of the action (left, right) for the scene's input, from the projection
// (not the planner's linearisation), the window shrunk by the template's half size scaled to the
// candidate zoom, the probabilities above and the gains log|S| - log|R| by LU determinants.
BruteForce brute_force(const FourCaseScene& s, double left_position, double right_position, double half_size_px) {
  using activesense::zoom::normal_cdf;
  const auto in = s.input();
  const auto& lens = s.lens;
  const activesense::geometry::PinholeIntrinsics<double> k[2] = {lens.intrinsics(left_position),
                                                                 lens.intrinsics(right_position)};
  const double sigma_px[2] = {lens.sigma_px(left_position), lens.sigma_px(right_position)};
  const double now_fx[2] = {lens.intrinsics(in.left_position).fx, lens.intrinsics(in.right_position).fx};
  const auto p = activesense::geometry::project(s.scene.head.cameras(in.joints, k[0], k[1]), in.position);
  REQUIRE(p.ok());
  const Eigen::Vector4d a_h = p.jacobian * s.horizontal * s.sd_horizontal_m;
  const Eigen::Vector4d a_v = p.jacobian * s.vertical * s.sd_vertical_m;
  // The construction: horizontal moves only u (rows 0, 2), vertical only v (rows 1, 3).
  REQUIRE(std::abs(a_h(1)) + std::abs(a_h(3)) < 1e-9 * a_h.norm());
  REQUIRE(std::abs(a_v(0)) + std::abs(a_v(2)) < 1e-9 * a_v.norm());
  // Coordinate i (uL, vL, uR, vR): camera i / 2, its window [lo, hi], its line coefficient.
  double lo[4], hi[4], sd[4], slope[4];
  for (int i = 0; i < 4; ++i) {
    const int camera = i / 2;
    const double margin = half_size_px * k[camera].fx / now_fx[camera];
    const int extent = i % 2 == 0 ? k[camera].width : k[camera].height;
    lo[i] = margin - 0.5;
    hi[i] = double(extent) - 0.5 - margin;
    sd[i] = sigma_px[camera];
    slope[i] = i % 2 == 0 ? a_h(i) : a_v(i);
  }
  const auto inside = [&](int i, double mean, double spread) {
    return normal_cdf((hi[i] - mean) / spread) - normal_cdf((lo[i] - mean) / spread);
  };
  const auto one = [&](int i) { return inside(i, p.pixels(i), std::hypot(slope[i], sd[i])); };
  const auto pair = [&](int i, int j) {
    const int n = 40000;
    const double range = 9.0, h = 2.0 * range / n;
    double sum = 0.0;
    for (int step = 0; step <= n; ++step) {
      const double t = -range + h * step;
      const double weight = step == 0 || step == n ? 1.0 : step % 2 ? 4.0 : 2.0;
      sum += weight * std::exp(-0.5 * t * t) * inside(i, p.pixels(i) + slope[i] * t, sd[i]) *
             inside(j, p.pixels(j) + slope[j] * t, sd[j]);
    }
    return sum * h / 3.0 / std::sqrt(2.0 * M_PI);
  };
  const double both = pair(0, 2) * pair(1, 3), left = one(0) * one(1), right = one(2) * one(3);
  BruteForce b;
  b.visibility.both = both;
  b.visibility.left_only = left - both;
  b.visibility.right_only = right - both;
  b.visibility.none = 1.0 - left - right + both;
  Eigen::Vector4d noise;
  noise << sd[0] * sd[0], sd[1] * sd[1], sd[2] * sd[2], sd[3] * sd[3];
  const Eigen::Matrix4d r = noise.asDiagonal();
  const Eigen::Matrix4d cov = p.jacobian * in.position_covariance * p.jacobian.transpose() + r;
  // LU with full pivoting: the closed-form 4x4 determinant cancels catastrophically here (S is a
  // rank-2 matrix of up to 1e5 px^2 plus the pixel noise, 0.1 to 0.8 px^2).
  const auto log_det = [](const auto& m) { return std::log(Eigen::MatrixXd(m).fullPivLu().determinant()); };
  b.gains.both = log_det(cov) - log_det(r);
  b.gains.left = log_det(cov.topLeftCorner<2, 2>()) - log_det(r.topLeftCorner<2, 2>());
  b.gains.right = log_det(cov.bottomRightCorner<2, 2>()) - log_det(r.bottomRightCorner<2, 2>());
  return b;
}

}  // namespace

TEST_CASE("planner: the four visibility cases and the decision equal a brute-force computation", "[zoom][planner]") {
  using activesense::zoom::VisibilityCases;
  const FourCaseScene s;
  const auto in = s.input();
  ZoomPlannerParameters<double> p;
  p.grid_size = 12;          // the lens range in 11 steps: every candidate checked by brute force
  p.refine_iterations = 0;   // the decision is a grid point, comparable exactly
  const auto planner = s.planner(p);

  // Every candidate's weights and gains, and the best action of each criterion by exhaustion.
  struct Best {
    double score = -1.0, runner_up = -1.0, left = -1.0, right = -1.0;
    void offer(double value, double l, double r) {
      if (value > score) {
        runner_up = score;
        score = value;
        left = l;
        right = r;
      } else {
        runner_up = std::max(runner_up, value);
      }
    }
  } best_paper, best_four;
  double largest[4] = {0.0, 0.0, 0.0, 0.0};  // of each case over the grid
  for (int i = 0; i < p.grid_size; ++i) {
    for (int j = 0; j < p.grid_size; ++j) {
      const double zl = 1000.0 * i / (p.grid_size - 1), zr = 1000.0 * j / (p.grid_size - 1);
      const auto e = planner.evaluate(in, zl, zr);
      const auto b = brute_force(s, zl, zr, p.template_half_size_px);
      INFO("action (" << zl << ", " << zr << "): planner both " << e.visibility.both << ", left only "
                      << e.visibility.left_only << ", right only " << e.visibility.right_only << ", none "
                      << e.visibility.none << "; brute force " << b.visibility.both << ", " << b.visibility.left_only
                      << ", " << b.visibility.right_only << ", " << b.visibility.none);
      REQUIRE(e.visibility.method == activesense::zoom::VisibilityMethod::paired);
      REQUIRE(e.visibility.both == Approx(b.visibility.both).margin(1e-7));
      REQUIRE(e.visibility.left_only == Approx(b.visibility.left_only).margin(1e-7));
      REQUIRE(e.visibility.right_only == Approx(b.visibility.right_only).margin(1e-7));
      REQUIRE(e.visibility.none == Approx(b.visibility.none).margin(1e-7));
      REQUIRE(e.visibility.left() == Approx(b.visibility.left()).margin(1e-7));
      REQUIRE(e.visibility.right() == Approx(b.visibility.right()).margin(1e-7));
      REQUIRE(e.gains.both == Approx(b.gains.both).epsilon(1e-9));
      REQUIRE(e.gains.left == Approx(b.gains.left).epsilon(1e-9));
      REQUIRE(e.gains.right == Approx(b.gains.right).epsilon(1e-9));
      const double paper = b.visibility.both * b.gains.both;
      const double four = paper + b.visibility.left_only * b.gains.left + b.visibility.right_only * b.gains.right;
      REQUIRE(e.expected_gain == Approx(paper).epsilon(1e-7));
      best_paper.offer(paper, zl, zr);
      best_four.offer(four, zl, zr);
      const double cases[4] = {b.visibility.both, b.visibility.left_only, b.visibility.right_only, b.visibility.none};
      for (int c = 0; c < 4; ++c) largest[c] = std::max(largest[c], cases[c]);
    }
  }
  // The input exercises every case: each has a probability of at least 0.2 somewhere.
  for (double q : largest) CHECK(q > 0.2);

  // The planner's decisions are the exhaustive ones, and they are clear (no near-ties).
  p.cases = VisibilityCases::four;
  const auto four = s.planner(p).plan(in);
  const auto paper = planner.plan(in);
  REQUIRE(four.status == ZoomStatus::ok);
  REQUIRE(paper.status == ZoomStatus::ok);
  INFO("paper: (" << paper.left_position << ", " << paper.right_position << "), E[g] " << paper.expected_gain
                  << ", both " << paper.visibility.both << "; four cases: (" << four.left_position << ", "
                  << four.right_position << "), E[g] " << four.expected_gain << ", both " << four.visibility.both
                  << ", left only " << four.visibility.left_only << ", right only " << four.visibility.right_only);
  REQUIRE(best_paper.score - best_paper.runner_up > 1e-3);
  REQUIRE(best_four.score - best_four.runner_up > 1e-3);
  CHECK(paper.left_position == Approx(best_paper.left).margin(1e-9));
  CHECK(paper.right_position == Approx(best_paper.right).margin(1e-9));
  CHECK(paper.expected_gain == Approx(best_paper.score).epsilon(1e-7));
  CHECK(four.left_position == Approx(best_four.left).margin(1e-9));
  CHECK(four.right_position == Approx(best_four.right).margin(1e-9));
  CHECK(four.expected_gain == Approx(best_four.score).epsilon(1e-7));
  // What the four cases are for: an action that keeps one camera on the target counts, so the
  // planner zooms one camera in further, accepting a one-camera observation, where eq. (5)
  // keeps both cameras on it.
  CHECK(paper.visibility.both > 0.95);
  CHECK(four.visibility.both < paper.visibility.both - 0.1);
  CHECK(four.visibility.left_only + four.visibility.right_only > 0.1);
  CHECK(std::max(four.left_position, four.right_position) > std::max(paper.left_position, paper.right_position));
}

TEST_CASE("planner: bad input is a status", "[zoom][planner]") {
  const ZoomScene scene;
  const auto planner = scene.planner();
  auto in = scene.input(far_target, 0.05);
  in.position_covariance(0, 0) = -1.0;
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  in = scene.input(far_target, 0.05);
  in.position(1) = std::nan("");
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  in = scene.input(far_target, 0.05);
  in.position = Eigen::Vector3d(-3.0, 0.0, 0.0);
  CHECK(planner.plan(in).status == ZoomStatus::behind_cameras);
  in = scene.input(far_target, 0.05);
  in.left_position = std::numeric_limits<double>::infinity();
  CHECK(planner.plan(in).status == ZoomStatus::invalid_input);
  ZoomPlannerParameters<double> p;
  p.grid_size = 1;
  CHECK_THROWS_AS(scene.planner(p), activesense::core::InvalidArgument);
  p = {};
  p.max_position_step = 0.0;
  CHECK_THROWS_AS(scene.planner(p), activesense::core::InvalidArgument);
}

TEST_CASE("planner in float", "[zoom][planner]") {
  const activesense::geometry::StereoHead<float> head(0.3f);
  const auto lens = activesense::geometry::ZoomLensModelf::parametric({500, 500, 319.5f, 239.5f, 640, 480}, 10.0f);
  const activesense::zoom::ZoomPlanner<float> planner(head, lens, lens);
  activesense::zoom::ZoomPlanningInput<float> in;
  in.position = Eigen::Vector3f(3.0f, 0.1f, -0.3f);
  in.position_covariance = Eigen::Matrix3f::Identity() * 1e-8f;
  in.joints = head.fixate(in.position).joints;
  const auto certain = planner.plan(in);
  REQUIRE(certain.status == ZoomStatus::ok);
  CHECK(certain.left_position == Approx(1000.0f));
  in.position_covariance = Eigen::Matrix3f::Identity() * 4.0f;
  CHECK(planner.plan(in).left_position == Approx(0.0f).margin(1.0f));
}
