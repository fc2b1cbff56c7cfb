#include "activesense/geometry/triangulation.hpp"

#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "activesense/estimation/consistency.hpp"
#include "activesense/geometry/stereo_head.hpp"

using activesense::core::deg_to_rad;
using activesense::geometry::HeadJointState;
using activesense::geometry::PinholeIntrinsics;
using activesense::geometry::project;
using activesense::geometry::StereoHead;
using activesense::geometry::triangulate;
using activesense::geometry::TriangulationStatus;

TEMPLATE_TEST_CASE("triangulation: project then triangulate returns the point", "[geometry][triangulation]", float,
                   double) {
  using S = TestType;
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  using Vec2 = Eigen::Matrix<S, 2, 1>;
  const StereoHead<S> head(S(0.3));
  const PinholeIntrinsics<S> kl{S(1500), S(1500), S(320), S(240), 640, 480};
  const PinholeIntrinsics<S> kr{S(700), S(700), S(318), S(243), 640, 480};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> x(0.8, 8.0), y(-1.0, 1.0), z(-1.0, 0.5), jitter(-0.03, 0.03);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 point(S(x(rng)), S(y(rng)), S(z(rng)));
    auto q = head.fixate(point).joints;
    q.tilt_rad += S(jitter(rng));
    q.vergence_left_rad += S(jitter(rng));
    q.vergence_right_rad += S(jitter(rng));
    const auto cameras = head.cameras(q, kl, kr);
    const auto p = project(cameras, point);
    REQUIRE(p.ok());
    const auto t = triangulate(cameras, Vec2(p.pixels.template head<2>()), Vec2(p.pixels.template tail<2>()));
    REQUIRE(t.ok());
    const double tolerance = std::is_same_v<S, float> ? 2e-4 * double(point.norm()) : 1e-9;
    REQUIRE((t.point - point).norm() == Approx(0).margin(tolerance));
    REQUIRE(double(t.rms_reprojection_px) < (std::is_same_v<S, float> ? 0.05 : 1e-6));
  }
}

TEST_CASE("triangulation: the covariance matches the scatter of noisy triangulations", "[geometry][triangulation]") {
  using Vec3 = Eigen::Vector3d;
  using Vec2 = Eigen::Vector2d;
  const StereoHead<double> head(0.3);
  const PinholeIntrinsics<double> k{800, 800, 320, 240, 640, 480};
  const Vec3 point(3.0, 0.2, -0.4);
  const auto cameras = head.cameras(head.fixate(point).joints, k, k);
  const auto exact = project(cameras, point);
  const double sigma = 0.5;
  const auto reference = triangulate(cameras, Vec2(exact.pixels.head<2>()), Vec2(exact.pixels.tail<2>()), sigma, sigma);
  REQUIRE(reference.ok());
  // NEES of each noisy triangulation against the truth, with its own covariance: its average
  // over 2000 runs lies in the 99 % band of chi2(3 * 2000) / 2000, i.e. about [2.86, 3.14],
  // when the first-order covariance is right.
  std::mt19937_64 rng(23);
  std::normal_distribution<double> noise(0.0, sigma);
  const int runs = 2000;
  double nees_sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    const Vec2 l = exact.pixels.head<2>() + Vec2(noise(rng), noise(rng));
    const Vec2 r = exact.pixels.tail<2>() + Vec2(noise(rng), noise(rng));
    const auto t = triangulate(cameras, l, r, sigma, sigma);
    REQUIRE(t.ok());
    const auto nees = activesense::estimation::normalised_error_squared(Vec3(t.point - point), t.covariance);
    REQUIRE(nees.ok());
    nees_sum += nees.value;
  }
  const auto band = activesense::estimation::average_consistency_band(3, runs, 0.99);
  CHECK(band.contains(nees_sum / runs));
}

TEMPLATE_TEST_CASE("triangulation: parallel rays, points behind, and non-finite input", "[geometry][triangulation]",
                   float, double) {
  using S = TestType;
  using Vec2 = Eigen::Matrix<S, 2, 1>;
  const StereoHead<S> head(S(0.3));
  const PinholeIntrinsics<S> k{S(800), S(800), S(320), S(240), 640, 480};
  const auto cameras = head.cameras({}, k, k);  // parallel optical axes
  // Both at the principal point: the rays are parallel (the point is at infinity).
  CHECK(triangulate(cameras, Vec2(S(320), S(240)), Vec2(S(320), S(240))).status ==
        TriangulationStatus::parallel_rays);
  // Diverging rays meet only behind the cameras.
  CHECK(triangulate(cameras, Vec2(S(200), S(240)), Vec2(S(440), S(240))).status ==
        TriangulationStatus::parallel_rays);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  CHECK(triangulate(cameras, Vec2(nan, S(240)), Vec2(S(300), S(240))).status == TriangulationStatus::not_finite);
  CHECK(triangulate(cameras, Vec2(S(330), S(240)), Vec2(S(300), S(240)), S(0)).status ==
        TriangulationStatus::not_finite);
  // A valid pair for contrast: a point 4 m ahead.
  const HeadJointState<S> zero;
  const auto p = project(head.cameras(zero, k, k), Eigen::Matrix<S, 3, 1>(S(4), 0, 0));
  CHECK(triangulate(cameras, Vec2(p.pixels.template head<2>()), Vec2(p.pixels.template tail<2>())).ok());
}
