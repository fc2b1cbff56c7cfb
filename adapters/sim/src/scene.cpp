#include "activesense/sim/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "activesense/core/check.hpp"

namespace activesense::sim {
namespace {

constexpr double room_half_m = 5.0;    // walls at x, y = +-5 m
constexpr double room_height_m = 3.0;  // the ceiling
constexpr double floor_texel_m = 0.01, wall_texel_m = 0.01, ceiling_texel_m = 0.04;
constexpr int floor_size = 1024, wall_width = 1024, wall_height = 512, ceiling_size = 256;
constexpr double wall_texel_z_m = room_height_m / wall_height;
constexpr double inf = std::numeric_limits<double>::infinity();

// The ray o + t d (d of any length) against a box (slabs in the box's frame): the nearest t > 0
// and the hit face's outward normal (world frame); false if it misses.
bool hit_box(const BodyBox& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t, Eigen::Vector3d& normal) {
  const Eigen::Matrix3d r = box.pose.linear();
  const Eigen::Vector3d ob = r.transpose() * (o - box.pose.translation()), db = r.transpose() * d;
  double t0 = 0.0, t1 = inf;
  int axis = -1;
  double sign = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double h = box.half_size_m[i];
    if (db[i] == 0.0) {
      if (std::abs(ob[i]) > h) return false;
      continue;
    }
    const double a = (-h - ob[i]) / db[i], b = (h - ob[i]) / db[i];
    const double near = std::min(a, b), far = std::max(a, b);
    if (near > t0) {
      t0 = near;
      axis = i;
      sign = db[i] > 0.0 ? -1.0 : 1.0;
    }
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  if (axis < 0) return false;  // the ray starts inside the box
  t = t0;
  normal = sign * r.col(axis);
  return true;
}

// The nearest body along the ray, nearer than `t`: updates t and `normal` and returns the body.
// Given their image boxes, only the bodies whose box holds the pixel (u, v) are tried.
const BodyBox* hit_bodies(const std::vector<BodyBox>& bodies, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                          double& t, Eigen::Vector3d& normal, const std::vector<cv::Rect>* boxes = nullptr, int u = 0,
                          int v = 0) {
  const BodyBox* nearest = nullptr;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (boxes && !(*boxes)[i].contains(cv::Point(u, v))) continue;
    double tb = 0.0;
    Eigen::Vector3d nb;
    if (hit_box(bodies[i], o, d, tb, nb) && tb < t) {
      t = tb;
      normal = nb;
      nearest = &bodies[i];
    }
  }
  return nearest;
}

// Noise at several scales, summed and scaled to the given mean and standard deviation: texture
// at every scale like a natural surface.
cv::Mat multiscale_noise(cv::Size size, cv::RNG& rng, double mean, double sd, std::initializer_list<int> cells) {
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  for (const int cell : cells) {
    cv::Mat coarse(std::max(2, size.height / cell), std::max(2, size.width / cell), CV_32F), fine;
    rng.fill(coarse, cv::RNG::NORMAL, 0.0, 1.0);
    cv::resize(coarse, fine, size, 0.0, 0.0, cv::INTER_CUBIC);
    sum += fine;
  }
  cv::Scalar m, s;
  cv::meanStdDev(sum, m, s);
  cv::Mat out;
  sum.convertTo(out, CV_8U, sd / s[0], mean - m[0] * sd / s[0]);
  return out;
}

// The labels printed around the object (LabelDesign), 512 x 256 texels once round the side.
// `printed`: a light textured ground with a large dark disc on one side, lines of "text" on
// another and a bar code on a third, so that every rotation looks different.
cv::Mat printed_label(cv::RNG& rng) {
  cv::Mat label = multiscale_noise({512, 256}, rng, 170.0, 18.0, {32, 8});
  cv::circle(label, {64, 120}, 52, cv::Scalar(40), cv::FILLED, cv::LINE_AA);
  cv::circle(label, {64, 120}, 22, cv::Scalar(210), cv::FILLED, cv::LINE_AA);
  cv::putText(label, "Active", {150, 80}, cv::FONT_HERSHEY_DUPLEX, 1.3, cv::Scalar(30), 3, cv::LINE_AA);
  cv::putText(label, "Sense", {160, 140}, cv::FONT_HERSHEY_DUPLEX, 1.3, cv::Scalar(60), 3, cv::LINE_AA);
  for (int i = 0; i < 5; ++i) {
    const int length = rng.uniform(60, 150);
    cv::rectangle(label, cv::Rect(150, 165 + 14 * i, length, 7), cv::Scalar(70), cv::FILLED);
  }
  for (int x = 340; x < 470;) {
    const int w = rng.uniform(2, 9);
    cv::rectangle(label, cv::Rect(x, 60, w, 130), cv::Scalar(25), cv::FILLED);
    x += w + rng.uniform(3, 10);
  }
  cv::rectangle(label, cv::Rect(0, 0, 512, 18), cv::Scalar(90), cv::FILLED);
  cv::rectangle(label, cv::Rect(0, 238, 512, 18), cv::Scalar(90), cv::FILLED);
  cv::GaussianBlur(label, label, cv::Size(0, 0), 1.2);
  return label;
}

// `banded`: a dark ground with a light band all round and, on the band, a word, a disc and a
// zigzag at different places round the side (a can's print).
cv::Mat banded_label(cv::RNG& rng) {
  cv::Mat label = multiscale_noise({512, 256}, rng, 80.0, 14.0, {32, 8});
  cv::rectangle(label, cv::Rect(0, 80, 512, 96), cv::Scalar(215), cv::FILLED);
  cv::putText(label, "Fizz", {20, 150}, cv::FONT_HERSHEY_DUPLEX, 1.9, cv::Scalar(35), 4, cv::LINE_AA);
  cv::circle(label, {290, 128}, 38, cv::Scalar(50), cv::FILLED, cv::LINE_AA);
  std::vector<cv::Point> zigzag;
  for (int x = 360; x <= 490; x += 13) zigzag.emplace_back(x, (x / 13) % 2 == 0 ? 95 : 160);
  cv::polylines(label, zigzag, false, cv::Scalar(30), 5, cv::LINE_AA);
  cv::GaussianBlur(label, label, cv::Size(0, 0), 1.2);
  return label;
}

// `plain`: little texture, a matte light ground (grey levels sd 6, like card), a faint ring
// (30 grey levels darker) and a darker band all round near the top; one half of the way round
// drawn twice, so that it looks the same after a half turn.
cv::Mat plain_label(cv::RNG& rng) {
  cv::Mat half = multiscale_noise({256, 256}, rng, 175.0, 6.0, {32, 8});
  cv::circle(half, {128, 128}, 22, cv::Scalar(145), 4, cv::LINE_AA);
  cv::rectangle(half, cv::Rect(0, 24, 256, 20), cv::Scalar(150), cv::FILLED);
  // Blurred as the half turn it is (wrapped round), then twice round the side.
  constexpr int pad = 8;
  cv::Mat padded, blurred, label;
  cv::copyMakeBorder(half, padded, 0, 0, pad, pad, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, blurred, cv::Size(0, 0), 1.2, 1.2, cv::BORDER_REPLICATE);
  const cv::Mat middle = blurred(cv::Rect(pad, 0, 256, 256));
  cv::hconcat(middle, middle, label);
  return label;
}

cv::Mat make_label(LabelDesign design, cv::RNG& rng) {
  switch (design) {
    case LabelDesign::banded: return banded_label(rng);
    case LabelDesign::plain: return plain_label(rng);
    case LabelDesign::printed: break;
  }
  return printed_label(rng);
}

float bilinear(const cv::Mat& texture, double x, double y) {
  const int w = texture.cols, h = texture.rows;
  if (x < 0.0 || x >= w) x -= w * std::floor(x / w);
  y = std::clamp(y, 0.0, double(h - 1));
  const int x0 = std::min(int(x), w - 1), y0 = std::min(int(y), h - 2);
  const int x1 = x0 + 1 == w ? 0 : x0 + 1;
  const float fx = float(x - x0), fy = float(y - y0);
  const std::uint8_t* r0 = texture.ptr<std::uint8_t>(y0);
  const std::uint8_t* r1 = texture.ptr<std::uint8_t>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x1]);
}

// floor(x) as an int, without a call into libm (x86-64 has no float floor instruction before
// SSE4.1). x is clamped to +-1e9 first (NaN to -1e9), so that a ray that meets nothing (a camera
// outside the room, t infinite) gives a defined texel instead of an overflowing conversion.
inline int floor_to_int(float x) {
  x = !(x >= -1e9f) ? -1e9f : (x > 1e9f ? 1e9f : x);
  const int i = int(x);
  return i - int(x < float(i));
}

// atan2(y, x) within 2e-6 rad (a polynomial of atan on [0, 1]; its largest error over 2e6
// points: 1.7e-6), without libm's call: the label's column (512 texels around) to 2e-4 texel.
double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y), hi = std::max(ax, ay);
  if (hi == 0.0) return 0.0;
  const double z = std::min(ax, ay) / hi, z2 = z * z;
  double a = z * (0.99997726 +
                  z2 * (-0.33262347 + z2 * (0.19354346 + z2 * (-0.11643287 + z2 * (0.05265332 + z2 * -0.01172120)))));
  if (ay > ax) a = 0.5 * core::pi<double> - a;
  if (x < 0.0) a = core::pi<double> - a;
  return y < 0.0 ? -a : a;
}

// The nearer positive root of a t^2 + 2 b t + c = 0, infinity if none.
double near_root(double a, double b, double c) {
  const double disc = b * b - a * c;
  if (!(disc >= 0.0) || a <= 0.0) return inf;
  const double s = std::sqrt(disc), inv_a = 1.0 / a;
  const double t0 = (-b - s) * inv_a, t1 = (-b + s) * inv_a;
  return t0 > 1e-9 ? t0 : (t1 > 1e-9 ? t1 : inf);
}

// The inward normal of the room's surface at a point on it.
Eigen::Vector3d room_normal(const Eigen::Vector3d& p) {
  const double to_floor = std::abs(p.z()), to_ceiling = std::abs(room_height_m - p.z());
  const double to_x = room_half_m - std::abs(p.x()), to_y = room_half_m - std::abs(p.y());
  const double nearest = std::min({to_floor, to_ceiling, to_x, to_y});
  if (nearest == to_floor) return Eigen::Vector3d::UnitZ();
  if (nearest == to_ceiling) return -Eigen::Vector3d::UnitZ();
  if (nearest == to_x) return Eigen::Vector3d(p.x() > 0.0 ? -1.0 : 1.0, 0.0, 0.0);
  return Eigen::Vector3d(0.0, p.y() > 0.0 ? -1.0 : 1.0, 0.0);
}

}  // namespace

Eigen::Vector2d WorldCamera::pixel(const Eigen::Vector3d& p) const {
  // The ray's normalised point xu = xd (1 + k1 |xd|^2): solve for |xd| by Newton's method
  // (monotone for the distortions a lens has, |k1| |xd|^2 < 1/3).
  const Eigen::Vector2d xu(p.x() / p.z(), p.y() / p.z());
  const double ru = xu.norm();
  double rd = ru;
  for (int i = 0; i < 20 && distortion_k1 != 0.0 && ru > 0.0; ++i) {
    const double f = rd * (1.0 + distortion_k1 * rd * rd) - ru, df = 1.0 + 3.0 * distortion_k1 * rd * rd;
    const double step = f / df;
    rd -= step;
    if (std::abs(step) < 1e-15) break;
  }
  const Eigen::Vector2d xd = ru > 0.0 ? Eigen::Vector2d(xu * (rd / ru)) : xu;
  return {intrinsics.fx * xd.x() + intrinsics.cx, intrinsics.fy * xd.y() + intrinsics.cy};
}

void ObjectParameters::validate() const {
  core::require(object_class >= 0, "object_class", object_class, "must not be negative");
  core::require(symmetry >= 1, "symmetry", symmetry, "must be at least 1");
  core::require_positive("semi_axis_x_m", semi_axis_x_m);
  core::require_positive("semi_axis_y_m", semi_axis_y_m);
  core::require_positive("height_m", height_m);
  core::require_positive("stand_height_m", stand_height_m);
  core::require_positive("stand_radius_m", stand_radius_m);
  core::require(centre_height_m() + height_m < room_height_m, "stand_height_m", stand_height_m,
                "puts the object above the ceiling");
  core::require(!grip_poses_rad.empty(), "grip_poses_rad", 0, "must name at least one direction");
  core::require(grip_acceptance_rad > 0.0 && grip_acceptance_rad < core::pi<double>, "grip_acceptance_rad",
                grip_acceptance_rad, "must be in (0, pi)");
}

Scene::Scene(const ObjectParameters& object, const LightingParameters& lighting)
    : object_(object), lighting_(lighting) {
  object_.validate();
  lighting_.validate();
  // Nothing shadows the object only while every lamp is above it (lifted by the gripper too).
  const double object_top_m = object_.stand_height_m + object_.height_m;
  for (const auto& source : lighting_.sources) {
    core::require(source.kind != LightSource::Kind::lamp || source.where.z() >= object_top_m + 0.3, "lamp height",
                  source.where.z(), "must be at least 0.3 m above the object's top");
  }
  cv::RNG rng(object_.texture_seed);
  floor_ = multiscale_noise({floor_size, floor_size}, rng, 110.0, 30.0, {64, 16, 4});
  wall_ = multiscale_noise({wall_width, wall_height}, rng, 150.0, 35.0, {64, 16, 4});
  ceiling_ = multiscale_noise({ceiling_size, ceiling_size}, rng, 200.0, 10.0, {32});
  label_ = make_label(object_.label, rng);
  // A source of irradiance e adds 255 specular e (n.h)^shininess: below half a grey level when
  // n.h is under the cutoff, for the brightest irradiance any source can bring the object (a lamp
  // at its least distance, the object's top up to 0.3 m below it; a window's and a camera light's
  // have no falloff).
  double brightest = 0.0;
  for (const auto& source : lighting_.sources) {
    const double falloff = source.kind == LightSource::Kind::lamp
                               ? std::pow(LightSource::lamp_reference_distance_m / (source.where.z() - object_top_m), 2)
                               : 1.0;
    brightest = std::max(brightest, source.intensity * falloff);
  }
  const double peak = 255.0 * lighting_.specular * brightest;
  highlight_cutoff_ = peak > 0.5 ? std::pow(0.5 / peak, 1.0 / lighting_.shininess) : 1.0;
  if (highlight_cutoff_ >= 1.0) return;  // no highlight reaches half a grey level
  highlight_table_.resize(1025);
  for (std::size_t k = 0; k < highlight_table_.size(); ++k) {
    const double nh = highlight_cutoff_ + (1.0 - highlight_cutoff_) * double(k) / double(highlight_table_.size() - 1);
    highlight_table_[k] = std::pow(nh, lighting_.shininess);
  }
}

void Scene::set_object_pose(double x_m, double y_m, double yaw_rad) {
  core::require(std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(yaw_rad), "object pose", x_m,
                "must be finite");
  core::require(placeable({x_m, y_m}), "object position", std::max(std::abs(x_m), std::abs(y_m)),
                "must be inside the room, 0.5 m from the walls");
  object_xy_ = {x_m, y_m};
  stand_xy_ = object_xy_;
  object_yaw_ = yaw_rad;
  cos_yaw_ = std::cos(yaw_rad);
  sin_yaw_ = std::sin(yaw_rad);
}

bool Scene::placeable(const Eigen::Vector2d& xy) {
  return std::abs(xy.x()) < room_half_m - 0.5 && std::abs(xy.y()) < room_half_m - 0.5;
}

Eigen::Vector3d Scene::object_centre() const {
  return {object_xy_.x(), object_xy_.y(), object_.centre_height_m() + lift_m_};
}

// The ray o + t d (d of any length) against the object: its elliptical cylinder and its top.
bool Scene::hit_object(const Eigen::Vector3d& o, const Eigen::Vector3d& d, SolidHit& hit) const {
  hit.t = inf;
  const double z0 = object_.stand_height_m + lift_m_, z1 = z0 + object_.height_m;
  const double inv_a = 1.0 / object_.semi_axis_x_m, inv_b = 1.0 / object_.semi_axis_y_m;
  // In the object frame, scaled so that the cross-section is the unit circle.
  const double c = cos_yaw_, s = sin_yaw_;
  const double px = o.x() - object_xy_.x(), py = o.y() - object_xy_.y();
  const double ox = (c * px + s * py) * inv_a, oy = (-s * px + c * py) * inv_b;
  const double dx = (c * d.x() + s * d.y()) * inv_a, dy = (-s * d.x() + c * d.y()) * inv_b;
  double t = near_root(dx * dx + dy * dy, ox * dx + oy * dy, ox * ox + oy * oy - 1.0);
  if (t < inf) {
    const double z = o.z() + t * d.z();
    if (z >= z0 && z <= z1) {
      const double X = ox + t * dx, Y = oy + t * dy;
      // The ellipse's normal (object frame, unscaled), rotated to the world.
      const double nx0 = X * inv_a, ny0 = Y * inv_b, inv_norm = 1.0 / std::sqrt(nx0 * nx0 + ny0 * ny0);
      hit = {t, Surface::object_side, {(c * nx0 - s * ny0) * inv_norm, (s * nx0 + c * ny0) * inv_norm, 0.0},
             fast_atan2(Y, X) * (label_.cols / (2.0 * core::pi<double>)),
             (z1 - z) / object_.height_m * (label_.rows - 1)};
    }
  }
  if (d.z() < 0.0 && o.z() > z1) {
    t = (z1 - o.z()) / d.z();
    const double X = ox + t * dx, Y = oy + t * dy;
    if (t < hit.t && X * X + Y * Y <= 1.0) hit = {t, Surface::object_top, Eigen::Vector3d::UnitZ(), 0.0, 0.0};
  }
  return hit.t < inf;
}

// The ray o + t d against the stand: a circular cylinder from the floor to stand_height_m.
bool Scene::hit_stand(const Eigen::Vector3d& o, const Eigen::Vector3d& d, SolidHit& hit) const {
  hit.t = inf;
  const double inv_r = 1.0 / object_.stand_radius_m, h = object_.stand_height_m;
  const double qx = (o.x() - stand_xy_.x()) * inv_r, qy = (o.y() - stand_xy_.y()) * inv_r;
  const double ex = d.x() * inv_r, ey = d.y() * inv_r;
  double t = near_root(ex * ex + ey * ey, qx * ex + qy * ey, qx * qx + qy * qy - 1.0);
  if (t < inf) {
    const double z = o.z() + t * d.z();
    if (z >= 0.0 && z <= h) hit = {t, Surface::stand, {qx + t * ex, qy + t * ey, 0.0}, 0.0, 0.0};
  }
  if (d.z() < 0.0 && o.z() > h) {
    t = (h - o.z()) / d.z();
    const double X = qx + t * ex, Y = qy + t * ey;
    if (t < hit.t && X * X + Y * Y <= 1.0) hit = {t, Surface::stand, Eigen::Vector3d::UnitZ(), 0.0, 0.0};
  }
  return hit.t < inf;
}

bool Scene::hit_solid(const Eigen::Vector3d& o, const Eigen::Vector3d& d, SolidHit& hit) const {
  SolidHit stand;
  hit_object(o, d, hit);
  if (hit_stand(o, d, stand) && stand.t < hit.t) hit = stand;
  return hit.t < inf;
}

bool Scene::shadowed(const Eigen::Vector3d& p, const Eigen::Vector3d& l, double distance_m, bool stand) const {
  // From just off the surface, so that the surface does not hide itself.
  const Eigen::Vector3d from = p + 1e-7 * l;
  SolidHit hit;
  if (hit_object(from, l, hit) && hit.t < distance_m) return true;
  return stand && hit_stand(from, l, hit) && hit.t < distance_m;
}

double Scene::light(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& camera, Occluders occluders,
                    const LightSource::Incidence* at_object, const Eigen::Vector3d* view, double* highlight) const {
  double e = lighting_.ambient;
  for (std::size_t i = 0; i < lighting_.sources.size(); ++i) {
    const auto& source = lighting_.sources[i];
    const bool on_camera = source.kind == LightSource::Kind::camera;
    const auto light = at_object && !on_camera ? at_object[i] : source.at(p, camera);
    const double cosine = n.dot(light.direction);
    if (!(cosine > 0.0)) continue;
    if (occluders != Occluders::none && lighting_.shadows && !on_camera &&
        shadowed(p, light.direction, light.distance_m, occluders == Occluders::object_and_stand)) {
      continue;
    }
    e += light.irradiance * cosine;
    if (highlight && !highlight_table_.empty()) {
      const double nh = std::min(1.0, n.dot((light.direction - *view).normalized()));
      if (nh > highlight_cutoff_) {
        // (n.h)^shininess from its table over [cutoff, 1], linearly interpolated.
        const double x = (nh - highlight_cutoff_) * double(highlight_table_.size() - 1) / (1.0 - highlight_cutoff_);
        const std::size_t k = std::min(std::size_t(x), highlight_table_.size() - 2);
        const double f = x - double(k);
        *highlight += light.irradiance * ((1.0 - f) * highlight_table_[k] + f * highlight_table_[k + 1]);
      }
    }
  }
  return e;
}

double Scene::irradiance(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& camera) const {
  return light(p, n, camera, Occluders::object_and_stand, nullptr, nullptr, nullptr);
}

float Scene::shade(const SolidHit& hit, const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& camera,
                   const LightSource::Incidence* at_object) const {
  if (hit.surface == Surface::stand) {
    // Lit exactly (the stand is 55 cm tall: its foot and top are far from the object's centre);
    // only the object shadows it (the object is convex and the sources are above the stand, so
    // nothing shadows the object), and its side only when the object is not over it.
    const bool top = hit.normal.z() > 0.5;
    const Occluders occluders = !top && stand_side_unshadowed() ? Occluders::none : Occluders::object;
    return float((top ? 70.0 : 90.0) * light(p, hit.normal, camera, occluders, nullptr, nullptr, nullptr));
  }
  const double albedo = hit.surface == Surface::object_side ? bilinear(label_, hit.column, hit.row) : 200.0;
  double highlight = 0.0;
  const double e = light(p, hit.normal, camera, Occluders::none, at_object, &d,
                         lighting_.specular > 0.0 ? &highlight : nullptr);
  return float(albedo * e + 255.0 * lighting_.specular * highlight);
}

float Scene::room_texel(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& distance,
                        Eigen::Vector3d& point) const {
  const double tx = d.x() > 0 ? (room_half_m - o.x()) / d.x() : (d.x() < 0 ? (-room_half_m - o.x()) / d.x() : inf);
  const double ty = d.y() > 0 ? (room_half_m - o.y()) / d.y() : (d.y() < 0 ? (-room_half_m - o.y()) / d.y() : inf);
  const double tz = d.z() > 0 ? (room_height_m - o.z()) / d.z() : (d.z() < 0 ? -o.z() / d.z() : inf);
  distance = std::min({tx, ty, tz});
  point = o + distance * d;
  if (distance == tz) {
    if (d.z() < 0) {
      return floor_.at<std::uint8_t>(int(std::floor(point.y() / floor_texel_m)) & (floor_size - 1),
                                     int(std::floor(point.x() / floor_texel_m)) & (floor_size - 1));
    }
    return ceiling_.at<std::uint8_t>(int(std::floor(point.y() / ceiling_texel_m)) & (ceiling_size - 1),
                                     int(std::floor(point.x() / ceiling_texel_m)) & (ceiling_size - 1));
  }
  const double along = distance == tx ? point.y() + (d.x() > 0 ? 0.0 : 3.0) : point.x() + (d.y() > 0 ? 6.0 : 9.0);
  const int row = std::clamp(int((room_height_m - point.z()) / wall_texel_z_m), 0, wall_height - 1);
  return wall_.at<std::uint8_t>(row, int(std::floor(along / wall_texel_m)) & (wall_width - 1));
}

Scene::SolidBoxes Scene::solid_boxes(const WorldCamera& camera) const {
  const auto& k = camera.intrinsics;
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse();
  // The corners, edge midpoints and face centres of the bounding box (27 points, so that the
  // edges' bending under distortion stays inside); the whole image when one is behind the camera.
  const auto box_of = [&](const Eigen::Vector2d& xy, double r, double z0, double z1) {
    double u0 = inf, v0 = inf, u1 = -inf, v1 = -inf;
    for (int i = 0; i < 27; ++i) {
      const Eigen::Vector3d point(xy.x() + r * (i % 3 - 1), xy.y() + r * (i / 3 % 3 - 1), z0 + 0.5 * (z1 - z0) * (i / 9));
      const Eigen::Vector3d p = camera_from_world * point;
      if (p.z() <= 1e-3) return cv::Rect(0, 0, k.width, k.height);
      const Eigen::Vector2d px = camera.pixel(p);
      u0 = std::min(u0, px.x()), u1 = std::max(u1, px.x()), v0 = std::min(v0, px.y()), v1 = std::max(v1, px.y());
    }
    const int x0 = int(std::floor(std::max(u0, -1.0))), y0 = int(std::floor(std::max(v0, -1.0)));
    const int x1 = int(std::ceil(std::min(u1, double(k.width)))), y1 = int(std::ceil(std::min(v1, double(k.height))));
    if (x1 < -1 || y1 < -1 || x0 > k.width || y0 > k.height) return cv::Rect();
    return cv::Rect(cv::Point(x0 - 1, y0 - 1), cv::Point(x1 + 2, y1 + 2)) & cv::Rect(0, 0, k.width, k.height);
  };
  const double reach = std::max(object_.semi_axis_x_m, object_.semi_axis_y_m);
  const double z0 = object_.stand_height_m + lift_m_;
  return {box_of(object_xy_, reach, z0, z0 + object_.height_m),
          box_of(stand_xy_, object_.stand_radius_m, 0.0, object_.stand_height_m)};
}

bool Scene::stand_side_unshadowed() const {
  const double reach = std::max(object_.semi_axis_x_m, object_.semi_axis_y_m);
  return lift_m_ >= 0.0 && (object_xy_ - stand_xy_).norm() + reach <= object_.stand_radius_m;
}

std::vector<cv::Rect> Scene::body_boxes(const WorldCamera& camera, const std::vector<BodyBox>& bodies) {
  const auto& k = camera.intrinsics;
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse();
  const auto clamp = [](double x, int size) { return int(std::clamp(x, -2.0, double(size) + 2.0)); };
  std::vector<cv::Rect> boxes;
  for (const auto& body : bodies) {
    double u0 = inf, v0 = inf, u1 = -inf, v1 = -inf;
    bool behind = false;
    // The corners, edge midpoints and face centres (the edges bend under distortion).
    for (int i = 0; i < 27 && !behind; ++i) {
      const Eigen::Vector3d at(i % 3 - 1, i / 3 % 3 - 1, i / 9 - 1);
      const Eigen::Vector3d p = camera_from_world * (body.pose * at.cwiseProduct(body.half_size_m));
      behind = p.z() <= 1e-3;
      const Eigen::Vector2d px = camera.pixel(p);
      u0 = std::min(u0, px.x()), u1 = std::max(u1, px.x()), v0 = std::min(v0, px.y()), v1 = std::max(v1, px.y());
    }
    boxes.push_back(behind ? cv::Rect(0, 0, k.width, k.height)
                           : cv::Rect(cv::Point(clamp(std::floor(u0), k.width) - 1, clamp(std::floor(v0), k.height) - 1),
                                      cv::Point(clamp(std::ceil(u1), k.width) + 2, clamp(std::ceil(v1), k.height) + 2)) &
                                 cv::Rect(0, 0, k.width, k.height));
  }
  return boxes;
}

void Scene::render_room_row(const Eigen::Vector3d& o, const RowRays& rays, const std::uint8_t* lit, std::uint8_t* row,
                            int begin, int end) const {
  // The same surfaces and texels as room_texel(), in single precision and without branches in
  // the intersection, so that the compiler vectorises it: positions in the room are below 10 m,
  // so float keeps them to a few micrometres, far under the 1 cm texel.
  const float ox = float(o.x()), oy = float(o.y()), oz = float(o.z());
  // The ray of pixel u: x c0 + (y c1 + c2 w) with x = (u - cx) / fx and the distortion's
  // w = 1 / (1 + k1 (x^2 + y^2)).
  const float c0x = float(rays.c0.x()), c0y = float(rays.c0.y()), c0z = float(rays.c0.z());
  const float ax = float(rays.y * rays.c1.x()), ay = float(rays.y * rays.c1.y()), az = float(rays.y * rays.c1.z());
  const float c2x = float(rays.c2.x()), c2y = float(rays.c2.y()), c2z = float(rays.c2.z());
  const float cx = float(rays.cx), inv_fx = float(rays.inv_fx), k1 = float(rays.k1), y2 = float(rays.y * rays.y);
  const float half = float(room_half_m), top = float(room_height_m);
  const std::uint8_t* floor = floor_.ptr<std::uint8_t>();
  const std::uint8_t* ceiling = ceiling_.ptr<std::uint8_t>();
  const std::uint8_t* wall = wall_.ptr<std::uint8_t>();
  for (int u = begin; u < end; ++u) {
    const float x = (float(u) - cx) * inv_fx, w = 1.0f / (1.0f + k1 * (x * x + y2));
    const float dx = x * c0x + ax + w * c2x, dy = x * c0y + ay + w * c2y, dz = x * c0z + az + w * c2z;
    // 1/0 is +-inf: a ray parallel to a pair of walls never meets them.
    const float tx = (std::copysign(half, dx) - ox) / dx;
    const float ty = (std::copysign(half, dy) - oy) / dy;
    const float tz = ((dz > 0.0f ? top : 0.0f) - oz) / dz;
    const float t = std::min(std::min(tx, ty), tz);
    const float px = ox + t * dx, py = oy + t * dy;
    std::uint8_t texel;
    int surface;  // the lit table's: floor, ceiling, the walls at x = +5, -5, y = +5, -5 m
    if (t == tz) {
      surface = dz < 0.0f ? 0 : 1;
      texel = dz < 0.0f ? floor[(floor_to_int((py * float(1.0 / floor_texel_m))) & (floor_size - 1)) * floor_size +
                                (floor_to_int((px * float(1.0 / floor_texel_m))) & (floor_size - 1))]
                        : ceiling[(floor_to_int((py * float(1.0 / ceiling_texel_m))) & (ceiling_size - 1)) * ceiling_size +
                                  (floor_to_int((px * float(1.0 / ceiling_texel_m))) & (ceiling_size - 1))];
    } else {
      surface = t == tx ? (dx > 0.0f ? 2 : 3) : (dy > 0.0f ? 4 : 5);
      const float pz = oz + t * dz;
      const float along = t == tx ? py + (dx > 0.0f ? 0.0f : 3.0f) : px + (dy > 0.0f ? 6.0f : 9.0f);
      const int r = std::clamp(floor_to_int((top - pz) * float(1.0 / wall_texel_z_m)), 0, wall_height - 1);
      texel = wall[r * wall_width + (floor_to_int((along * float(1.0 / wall_texel_m))) & (wall_width - 1))];
    }
    row[u] = lit[surface * 256 + texel];
  }
}

// Where on the floor the object and stand may shadow each source's light: their bounding
// boxes' corners projected along the light onto the floor (the sources are above them).
std::vector<Scene::FloorShadow> Scene::floor_shadows() const {
  std::vector<FloorShadow> shadows;
  if (!lighting_.shadows) return shadows;
  const double reach = std::max(object_.semi_axis_x_m, object_.semi_axis_y_m);
  const double z0 = object_.stand_height_m + lift_m_;
  for (std::size_t i = 0; i < lighting_.sources.size(); ++i) {
    const auto& source = lighting_.sources[i];
    if (source.kind == LightSource::Kind::camera || !(source.intensity > 0.0)) continue;
    FloorShadow shadow{i, Eigen::Vector2d::Constant(inf), Eigen::Vector2d::Constant(-inf)};
    const auto add_box = [&](const Eigen::Vector2d& xy, double r, double bottom, double top) {
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner(xy.x() + (k & 1 ? r : -r), xy.y() + (k & 2 ? r : -r), k & 4 ? top : bottom);
        const Eigen::Vector3d l = source.at(corner, corner).direction;
        const Eigen::Vector2d on_floor = corner.head<2>() - (corner.z() / l.z()) * l.head<2>();
        shadow.low = shadow.low.cwiseMin(on_floor).cwiseMin(corner.head<2>());
        shadow.high = shadow.high.cwiseMax(on_floor).cwiseMax(corner.head<2>());
      }
    };
    add_box(object_xy_, reach, z0, z0 + object_.height_m);
    add_box(stand_xy_, object_.stand_radius_m, 0.0, object_.stand_height_m);
    shadows.push_back(shadow);
  }
  return shadows;
}

// The image box of the floor rectangle [low, high]: its outline cut at the camera's near plane,
// sampled along every edge (a distorted line bends) and projected.
cv::Rect Scene::floor_box(const WorldCamera& camera, const Eigen::Vector2d& low, const Eigen::Vector2d& high) {
  const auto& k = camera.intrinsics;
  // pixel() holds for pincushion distortion only near the image: the whole image then.
  if (camera.distortion_k1 < 0.0) return {0, 0, k.width, k.height};
  constexpr double near_m = 1e-3;
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse();
  const std::array<Eigen::Vector3d, 4> corners{
      camera_from_world * Eigen::Vector3d(low.x(), low.y(), 0.0), camera_from_world * Eigen::Vector3d(high.x(), low.y(), 0.0),
      camera_from_world * Eigen::Vector3d(high.x(), high.y(), 0.0), camera_from_world * Eigen::Vector3d(low.x(), high.y(), 0.0)};
  std::vector<Eigen::Vector3d> outline;  // Sutherland-Hodgman against z >= near_m
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector3d& a = corners[i];
    const Eigen::Vector3d& b = corners[(i + 1) % corners.size()];
    if (a.z() >= near_m) outline.push_back(a);
    if ((a.z() >= near_m) != (b.z() >= near_m)) outline.push_back(a + (near_m - a.z()) / (b.z() - a.z()) * (b - a));
  }
  double u0 = inf, v0 = inf, u1 = -inf, v1 = -inf;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector3d& a = outline[i];
    const Eigen::Vector3d& b = outline[(i + 1) % outline.size()];
    for (int step = 0; step < 16; ++step) {
      const Eigen::Vector2d px = camera.pixel(a + (step / 16.0) * (b - a));
      u0 = std::min(u0, px.x()), u1 = std::max(u1, px.x()), v0 = std::min(v0, px.y()), v1 = std::max(v1, px.y());
    }
  }
  if (!(u0 <= u1) || !(v0 <= v1)) return {};
  const auto clamp = [](double x, int n) { return int(std::clamp(x, -2.0, double(n) + 2.0)); };
  return cv::Rect(cv::Point(clamp(std::floor(u0), k.width) - 2, clamp(std::floor(v0), k.height) - 2),
                  cv::Point(clamp(std::ceil(u1), k.width) + 3, clamp(std::ceil(v1), k.height) + 3)) &
         cv::Rect(0, 0, k.width, k.height);
}

void Scene::render(const WorldCamera& camera, double gain, cv::Mat& out, const std::vector<BodyBox>& bodies) const {
  const auto& k = camera.intrinsics;
  k.validate();
  out.create(k.height, k.width, CV_8U);
  const Eigen::Matrix3d r = camera.world_from_camera.linear();
  const Eigen::Vector3d o = camera.world_from_camera.translation();
  const SolidBoxes boxes = solid_boxes(camera);
  const std::vector<cv::Rect> per_body = body_boxes(camera, bodies);
  cv::Rect body_box;
  for (const auto& box : per_body) body_box |= box;
  // The room's texels under the light, per surface: each surface lit as at its centre (the
  // floor's under the stand), without shadows; a camera light lights the room as if facing it
  // (the camera's position handed to light() is one metre along the surface's normal), so
  // that the headlight shows the room's textures as they are.
  static const std::array<Eigen::Vector3d, 6> normals{
      Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX(),
      Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY()};
  const std::array<Eigen::Vector3d, 6> centres{
      Eigen::Vector3d(stand_xy_.x(), stand_xy_.y(), 0.0), Eigen::Vector3d(0.0, 0.0, room_height_m),
      Eigen::Vector3d(room_half_m, 0.0, 0.5 * room_height_m), Eigen::Vector3d(-room_half_m, 0.0, 0.5 * room_height_m),
      Eigen::Vector3d(0.0, room_half_m, 0.5 * room_height_m), Eigen::Vector3d(0.0, -room_half_m, 0.5 * room_height_m)};
  std::array<std::uint8_t, 6 * 256> lit;
  for (std::size_t surface = 0; surface < 6; ++surface) {
    const double e = light(centres[surface], normals[surface], centres[surface] + normals[surface], Occluders::none,
                           nullptr, nullptr, nullptr);
    const float scale = float(gain * e);
    for (int i = 0; i < 256; ++i) lit[surface * 256 + std::size_t(i)] = cv::saturate_cast<std::uint8_t>(scale * float(i));
  }
  // The room's sources light the object as at its centre: it is 22 cm tall and 9 cm across, a
  // lamp 2 m away or more (with the defaults within 3 degrees and 7 % over it).
  std::vector<LightSource::Incidence> at_object;
  for (const auto& source : lighting_.sources) at_object.push_back(source.at(object_centre(), o));
  const auto shadows = floor_shadows();
  cv::Rect shadow_box;
  for (const auto& shadow : shadows) shadow_box |= floor_box(camera, shadow.low, shadow.high);
  // Per row: the object, stand and bodies inside their boxes first, then the room where none of
  // them was hit (in runs), then the floor's shadows on the room's pixels.
  const auto in_rows = [](const cv::Rect& box, int v) { return v >= box.y && v < box.br().y; };
  const auto in_columns = [](const cv::Rect& box, int u) { return u >= box.x && u < box.br().x; };
  std::vector<std::uint8_t> covered(std::size_t(k.width), 0);
  for (int v = 0; v < k.height; ++v) {
    std::uint8_t* row = out.ptr<std::uint8_t>(v);
    const RowRays rays{r.col(0), r.col(1), r.col(2), (v - k.cy) / k.fy, k.cx, 1.0 / k.fx, camera.distortion_k1};
    const bool object_row = in_rows(boxes.object, v), stand_row = in_rows(boxes.stand, v),
               body_row = in_rows(body_box, v);
    int begin = k.width, end = 0;  // the span the three boxes cover in this row
    for (const auto& [box, holds] : {std::pair{boxes.object, object_row}, std::pair{boxes.stand, stand_row},
                                     std::pair{body_box, body_row}}) {
      if (holds) begin = std::min(begin, box.x), end = std::max(end, box.br().x);
    }
    for (int u = begin; u < end; ++u) {
      const Eigen::Vector3d d = rays.at(u);
      SolidHit hit, stand;
      bool solid = object_row && in_columns(boxes.object, u) && hit_object(o, d, hit);
      if (stand_row && in_columns(boxes.stand, u) && hit_stand(o, d, stand) && (!solid || stand.t < hit.t)) {
        hit = stand;
        solid = true;
      }
      covered[std::size_t(u)] = 1;
      if (body_row && in_columns(body_box, u)) {
        double t = solid ? hit.t : inf;
        Eigen::Vector3d normal;
        if (const BodyBox* body = hit_bodies(bodies, o, d, t, normal, &per_body, u, v)) {
          row[u] = cv::saturate_cast<std::uint8_t>(
              gain * body->albedo * light(o + t * d, normal, o, Occluders::none, nullptr, nullptr, nullptr));
          continue;
        }
      }
      if (solid) {
        row[u] = cv::saturate_cast<std::uint8_t>(gain * shade(hit, o + hit.t * d, d / d.norm(), o, at_object.data()));
      } else {
        covered[std::size_t(u)] = 0;
      }
    }
    // The room: before the span, the runs in it that no solid or body covers, after it.
    render_room_row(o, rays, lit.data(), row, 0, std::min(begin, k.width));
    for (int u = begin; u < end;) {
      if (covered[std::size_t(u)]) {
        ++u;
        continue;
      }
      int run_end = u;
      while (run_end < end && !covered[std::size_t(run_end)]) ++run_end;
      render_room_row(o, rays, lit.data(), row, u, run_end);
      u = run_end;
    }
    render_room_row(o, rays, lit.data(), row, std::max(end, begin), k.width);
    if (in_rows(shadow_box, v)) {
      // The floor's shadows: the point's light with its hidden sources left out, against the
      // light the row was drawn with.
      for (int u = shadow_box.x; u < shadow_box.br().x; ++u) {
        if (u >= begin && u < end && covered[std::size_t(u)]) continue;  // a solid or body is nearer
        const Eigen::Vector3d d = rays.at(u);
        if (!(d.z() < 0.0)) continue;
        const Eigen::Vector3d p = o - (o.z() / d.z()) * d;
        if (!(std::abs(p.x()) < room_half_m && std::abs(p.y()) < room_half_m)) continue;  // a wall is nearer
        // The light the point gets and the part of it the object and stand hide, from the
        // sources whose shadow rectangle holds it.
        const Eigen::Vector2d on_floor = p.head<2>();
        if (std::none_of(shadows.begin(), shadows.end(), [&](const FloorShadow& rectangle) { return rectangle.holds(on_floor); })) {
          continue;
        }
        double total = lighting_.ambient, lost = 0.0;
        for (std::size_t i = 0, next = 0; i < lighting_.sources.size(); ++i) {
          const auto& source = lighting_.sources[i];
          const auto incidence = source.at(p, o);
          // A camera light lights the room as if facing it (the tables above); never shadowed.
          const double term = source.kind == LightSource::Kind::camera
                                  ? incidence.irradiance
                                  : incidence.irradiance * std::max(0.0, incidence.direction.z());
          total += term;
          if (next == shadows.size() || shadows[next].source != i) continue;
          const auto& shadow = shadows[next++];
          if (term > 0.0 && shadow.holds(on_floor) && shadowed(p, incidence.direction, incidence.distance_m, true)) {
            lost += term;
          }
        }
        if (lost > 0.0) row[u] = cv::saturate_cast<std::uint8_t>(row[u] * ((total - lost) / total));
      }
    }
  }
}

Hit Scene::trace(const WorldCamera& camera, double u, double v, const std::vector<BodyBox>& bodies) const {
  const auto& k = camera.intrinsics;
  const Eigen::Matrix3d r = camera.world_from_camera.linear();
  const RowRays rays{r.col(0), r.col(1), r.col(2), (v - k.cy) / k.fy, k.cx, 1.0 / k.fx, camera.distortion_k1};
  const Eigen::Vector3d d = rays.at(u).normalized();
  const Eigen::Vector3d o = camera.world_from_camera.translation();
  Hit hit;
  SolidHit solid;
  const bool on_solid = hit_solid(o, d, solid);
  double t = on_solid ? solid.t : inf;
  Eigen::Vector3d normal;
  if (hit_bodies(bodies, o, d, t, normal)) return {Surface::robot, o + t * d, t, normal};
  if (on_solid) return {solid.surface, o + solid.t * d, solid.t, solid.normal};
  hit.surface = Surface::room;
  room_texel(o, d, hit.distance, hit.point);
  hit.normal = room_normal(hit.point);
  return hit;
}

}  // namespace activesense::sim
