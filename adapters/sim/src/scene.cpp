#include "activesense/sim/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/core/check.hpp"

namespace activesense::sim {
namespace {

constexpr double room_half_m = 5.0;    // walls at x, y = +-5 m
constexpr double room_height_m = 3.0;  // the ceiling
constexpr double floor_texel_m = 0.01, wall_texel_m = 0.01, ceiling_texel_m = 0.04;
constexpr int floor_size = 1024, wall_width = 1024, wall_height = 512, ceiling_size = 256;
constexpr double wall_texel_z_m = room_height_m / wall_height;
// The room's textures in one buffer (Scene::room_texels_), row by row: the floor, the ceiling,
// the walls (once round the room).
constexpr int ceiling_texels_offset = floor_size * floor_size;
constexpr int wall_texels_offset = ceiling_texels_offset + ceiling_size * ceiling_size;
constexpr int room_texel_count = wall_texels_offset + wall_width * wall_height;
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

// The label's grey level at texture coordinates (x, y), bilinearly interpolated; x wraps round
// the side (it must lie in [-w, 2 w): ObjectRay's column is in [-w / 2, w / 2]).
inline float label_texel(const cv::Mat& label, double x, double y) {
  const int w = label.cols, h = label.rows;
  x = x < 0.0 ? x + w : (x >= w ? x - w : x);
  y = std::clamp(y, 0.0, double(h - 1));
  const int x0 = std::min(int(x), w - 1), y0 = std::min(int(y), h - 2);
  const int x1 = x0 + 1 == w ? 0 : x0 + 1;
  const float fx = float(x - x0), fy = float(y - y0);
  const std::uint8_t* r0 = label.data + std::size_t(y0) * label.step;
  const std::uint8_t* r1 = r0 + label.step;
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x1]);
}

#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__)
#define ACTIVESENSE_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ACTIVESENSE_VECTOR_CLONES
#endif
// The loop that follows writes arrays that do not overlap what it reads (GCC's ivdep; Clang's
// nearest, vectorize(assume_safety), also forces the vectorisation and warns where it cannot, as
// in an -O1 sanitizer build).
#if defined(__GNUC__) && !defined(__clang__)
#define ACTIVESENSE_INDEPENDENT _Pragma("GCC ivdep")
#else
#define ACTIVESENSE_INDEPENDENT
#endif

// c ? a : b without a branch (GCC's vectoriser leaves nested conditional ints as branches).
inline std::int32_t select(bool c, std::int32_t a, std::int32_t b) {
  const std::int32_t all = -std::int32_t(c);
  return (a & all) | (b & ~all);
}

// floor(x) as an int, without a call into libm (x86-64 has no float floor instruction before
// SSE4.1). x is clamped to +-1e9 first (NaN to -1e9), so that a ray that meets nothing (a camera
// outside the room, t infinite) gives a defined texel instead of an overflowing conversion.
inline int floor_to_int(float x) {
  x = std::min(1e9f, std::max(-1e9f, x));  // std::max(-1e9f, NaN) is -1e9f
  const int i = int(x);
  return i - int(x < float(i));
}

// atan2(y, x) within 2e-6 rad (a polynomial of atan on [0, 1]; its largest error over 2e6
// points: 1.7e-6), without libm's call: the label's column (512 texels around) to 2e-4 texel.
// Without branches (they would keep render's row loops from vectorising).
inline double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y), hi = std::max(ax, ay);
  const double z = std::min(ax, ay) / (hi == 0.0 ? 1.0 : hi), z2 = z * z;
  double a = z * (0.99997726 +
                  z2 * (-0.33262347 + z2 * (0.19354346 + z2 * (-0.11643287 + z2 * (0.05265332 + z2 * -0.01172120)))));
  a = ay > ax ? 0.5 * core::pi<double> - a : a;
  a = x < 0.0 ? core::pi<double> - a : a;
  return y < 0.0 ? -a : a;
}

// The nearer positive root of a t^2 + 2 b t + c = 0, infinity if none (without branches).
inline double near_root(double a, double b, double c) {
  const double disc = b * b - a * c;
  const bool real = (disc >= 0.0) & (a > 0.0);
  const double s = std::sqrt(real ? disc : 0.0), inv_a = 1.0 / (real ? a : 1.0);
  const double t0 = (-b - s) * inv_a, t1 = (-b + s) * inv_a;
  // t0 <= t1 (a > 0): the nearer one beyond the start.
  const double t = std::min(t0 > 1e-9 ? t0 : inf, t1 > 1e-9 ? t1 : inf);
  return real ? t : inf;
}

// The object's elliptical cylinder and top where a ray meets it, for ObjectRay.
struct ObjectShape {
  double x, y;          // its axis on the floor
  double c, s;          // its yaw's cosine and sine
  double inv_a, inv_b;  // 1 / its semi-axes
  double z0, z1;        // its bottom and top
  double height, columns_per_rad, last_row;  // the label's texture coordinates
};

ObjectShape object_shape(const ObjectParameters& object, const Eigen::Vector2d& xy, double cos_yaw, double sin_yaw,
                         double lift_m, const cv::Mat& label) {
  const double z0 = object.stand_height_m + lift_m;
  return {xy.x(), xy.y(), cos_yaw, sin_yaw, 1.0 / object.semi_axis_x_m, 1.0 / object.semi_axis_y_m, z0,
          z0 + object.height_m, object.height_m, label.cols / (2.0 * core::pi<double>), double(label.rows - 1)};
}

// The ray o + t d (d of any length) against the object, as plain numbers and without branches
// so that render's row of rays vectorises: t (infinite if it misses), the surface (0: none,
// 1: side, 2: top), the outward normal's x and y (world frame; the top's is +z) and on the side
// the label's texture coordinates.
struct ObjectRay {
  double t, surface, nx, ny, column, row;
};

inline ObjectRay object_ray(const ObjectShape& k, double o_x, double o_y, double o_z, double d_x, double d_y,
                            double d_z) {
  // In the object frame, scaled so that the cross-section is the unit circle.
  const double px = o_x - k.x, py = o_y - k.y;
  const double ox = (k.c * px + k.s * py) * k.inv_a, oy = (-k.s * px + k.c * py) * k.inv_b;
  const double dx = (k.c * d_x + k.s * d_y) * k.inv_a, dy = (-k.s * d_x + k.c * d_y) * k.inv_b;
  const double t_side = near_root(dx * dx + dy * dy, ox * dx + oy * dy, ox * ox + oy * oy - 1.0);
  const double z = o_z + t_side * d_z;
  const bool side = (z >= k.z0) & (z <= k.z1);  // false for a miss: z is infinite or NaN
  const double X = ox + t_side * dx, Y = oy + t_side * dy;
  // The ellipse's normal (object frame, unscaled), rotated to the world.
  const double nx0 = X * k.inv_a, ny0 = Y * k.inv_b, inv_norm = 1.0 / std::sqrt(nx0 * nx0 + ny0 * ny0);
  const double t_near = side ? t_side : inf;
  const double t_top = (k.z1 - o_z) / d_z;
  const double top_x = ox + t_top * dx, top_y = oy + t_top * dy;
  const bool top = (d_z < 0.0) & (o_z > k.z1) & (t_top < t_near) & (top_x * top_x + top_y * top_y <= 1.0);
  return {top ? t_top : t_near,
          top ? 2.0 : (side ? 1.0 : 0.0),
          top ? 0.0 : (k.c * nx0 - k.s * ny0) * inv_norm,
          top ? 0.0 : (k.s * nx0 + k.c * ny0) * inv_norm,
          top ? 0.0 : fast_atan2(Y, X) * k.columns_per_rad,
          top ? 0.0 : (k.z1 - z) / k.height * k.last_row};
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
  room_texels_.resize(room_texel_count);
  const auto into_room = [&](const cv::Mat& texture, int offset) {
    std::copy(texture.datastart, texture.dataend, room_texels_.begin() + offset);
  };
  const cv::Mat floor = multiscale_noise({floor_size, floor_size}, rng, 110.0, 30.0, {64, 16, 4});
  const cv::Mat wall = multiscale_noise({wall_width, wall_height}, rng, 150.0, 35.0, {64, 16, 4});
  into_room(floor, 0);
  into_room(wall, wall_texels_offset);
  into_room(multiscale_noise({ceiling_size, ceiling_size}, rng, 200.0, 10.0, {32}), ceiling_texels_offset);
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
  const ObjectShape shape = object_shape(object_, object_xy_, cos_yaw_, sin_yaw_, lift_m_, label_);
  const ObjectRay ray = object_ray(shape, o.x(), o.y(), o.z(), d.x(), d.y(), d.z());
  const bool top = ray.surface == 2.0;
  hit = {ray.t, ray.surface == 0.0 ? Surface::room : (top ? Surface::object_top : Surface::object_side),
         {ray.nx, ray.ny, top ? 1.0 : 0.0}, ray.column, ray.row};
  return ray.surface != 0.0;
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
  // Only the object's t (inlined, the rest of object_ray is left out).
  const ObjectShape shape = object_shape(object_, object_xy_, cos_yaw_, sin_yaw_, lift_m_, label_);
  if (object_ray(shape, from.x(), from.y(), from.z(), l.x(), l.y(), l.z()).t < distance_m) return true;
  SolidHit hit;
  return stand && hit_stand(from, l, hit) && hit.t < distance_m;
}

double Scene::light(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& camera,
                    Occluders occluders) const {
  double e = lighting_.ambient;
  for (const auto& source : lighting_.sources) {
    const bool on_camera = source.kind == LightSource::Kind::camera;
    const auto light = source.at(p, camera);
    const double cosine = n.dot(light.direction);
    if (!(cosine > 0.0)) continue;
    if (occluders != Occluders::none && lighting_.shadows && !on_camera &&
        shadowed(p, light.direction, light.distance_m, occluders == Occluders::object_and_stand)) {
      continue;
    }
    e += light.irradiance * cosine;
  }
  return e;
}

double Scene::irradiance(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& camera) const {
  return light(p, n, camera, Occluders::object_and_stand);
}

float Scene::shade_stand(const SolidHit& hit, const Eigen::Vector3d& p, const Eigen::Vector3d& camera) const {
  // Lit exactly (the stand is 55 cm tall: its foot and top are far from the object's centre);
  // only the object shadows it (the object is convex and the sources are above the stand, so
  // nothing shadows the object), and its side only when the object is not over it.
  const bool top = hit.normal.z() > 0.5;
  const Occluders occluders = !top && stand_side_unshadowed() ? Occluders::none : Occluders::object;
  return float((top ? 70.0 : 90.0) * light(p, hit.normal, camera, occluders));
}

ACTIVESENSE_VECTOR_CLONES void Scene::render_object_row(const Eigen::Vector3d& o, const RowRays& rays, int begin,
                                                       int end, const LightSource::Incidence* at_object,
                                                       ObjectRow& out) const {
  const int n = end - begin;
  const ObjectShape shape = object_shape(object_, object_xy_, cos_yaw_, sin_yaw_, lift_m_, label_);
  // Distinct arrays: ACTIVESENSE_INDEPENDENT tells the compiler so.
  double *dx = out.dx.data(), *dy = out.dy.data(), *dz = out.dz.data(), *t = out.t.data();
  double *surface = out.surface.data(), *nx = out.nx.data(), *ny = out.ny.data();
  double *column = out.column.data(), *row = out.row.data(), *e = out.irradiance.data();
  double *highlight = out.highlight.data(), *nh = out.half_cosine.data();
  double *vx = out.vx.data(), *vy = out.vy.data(), *vz = out.vz.data();
  // The rays (RowRays::at) and their hits.
  const double c0x = rays.c0.x(), c0y = rays.c0.y(), c0z = rays.c0.z(), c1x = rays.c1.x(), c1y = rays.c1.y(),
               c1z = rays.c1.z(), c2x = rays.c2.x(), c2y = rays.c2.y(), c2z = rays.c2.z(), y = rays.y;
  const double cx = rays.cx, inv_fx = rays.inv_fx, k1 = rays.k1, ambient = lighting_.ambient;
  const double ox = o.x(), oy = o.y(), oz = o.z();
  ACTIVESENSE_INDEPENDENT
  for (int i = 0; i < n; ++i) {
    const double x = (double(begin + i) - cx) * inv_fx, q = 1.0 + k1 * (x * x + y * y);
    dx[i] = x * c0x + y * c1x + c2x / q;
    dy[i] = x * c0y + y * c1y + c2y / q;
    dz[i] = x * c0z + y * c1z + c2z / q;
    const ObjectRay ray = object_ray(shape, ox, oy, oz, dx[i], dy[i], dz[i]);
    t[i] = ray.t, surface[i] = ray.surface, nx[i] = ray.nx, ny[i] = ray.ny, column[i] = ray.column, row[i] = ray.row;
    e[i] = ambient, highlight[i] = 0.0;
    const double inv_norm = 1.0 / std::sqrt(dx[i] * dx[i] + dy[i] * dy[i] + dz[i] * dz[i]);  // the unit ray
    vx[i] = dx[i] * inv_norm, vy[i] = dy[i] * inv_norm, vz[i] = dz[i] * inv_norm;
  }
  // The light, source by source: a camera light from the camera, the room's as at the object's
  // centre.
  const bool highlights = lighting_.specular > 0.0 && !highlight_table_.empty();
  for (std::size_t k = 0; k < lighting_.sources.size(); ++k) {
    const bool on_camera = lighting_.sources[k].kind == LightSource::Kind::camera;
    const double irradiance = on_camera ? lighting_.sources[k].intensity : at_object[k].irradiance;
    // Lambert's cosine and the Blinn-Phong half vector's cosine with the normal (seen along the
    // unit ray), from the light's unit direction.
    const auto lit_by = [&](int i, double lx, double ly, double lz) {
      const double nz = surface[i] == 2.0 ? 1.0 : 0.0;
      const double cosine = nx[i] * lx + ny[i] * ly + nz * lz;
      const bool lit = cosine > 0.0;
      e[i] += lit ? irradiance * cosine : 0.0;
      const double hx = lx - vx[i], hy = ly - vy[i], hz = lz - vz[i];
      const double h2 = hx * hx + hy * hy + hz * hz, length = h2 > 0.0 ? std::sqrt(h2) : 1.0;
      nh[i] = lit ? std::min(1.0, (nx[i] * hx + ny[i] * hy + nz * hz) / length) : -inf;
    };
    if (on_camera) {
      ACTIVESENSE_INDEPENDENT
      for (int i = 0; i < n; ++i) {
        const double px = ox + t[i] * dx[i], py = oy + t[i] * dy[i], pz = oz + t[i] * dz[i];
        const double to_x = ox - px, to_y = oy - py, to_z = oz - pz;
        const double distance = std::sqrt(to_x * to_x + to_y * to_y + to_z * to_z);
        lit_by(i, to_x / distance, to_y / distance, to_z / distance);
      }
    } else {
      const Eigen::Vector3d l = at_object[k].direction;
      ACTIVESENSE_INDEPENDENT
      for (int i = 0; i < n; ++i) lit_by(i, l.x(), l.y(), l.z());
    }
    if (!highlights) continue;
    for (int i = 0; i < n; ++i) {
      if (!(nh[i] > highlight_cutoff_)) continue;
      // (n.h)^shininess from its table over [cutoff, 1], linearly interpolated.
      const double x = (nh[i] - highlight_cutoff_) * double(highlight_table_.size() - 1) / (1.0 - highlight_cutoff_);
      const std::size_t j = std::min(std::size_t(x), highlight_table_.size() - 2);
      const double f = x - double(j);
      highlight[i] += irradiance * ((1.0 - f) * highlight_table_[j] + f * highlight_table_[j + 1]);
    }
  }
  const double specular = 255.0 * lighting_.specular;
  for (int i = 0; i < n; ++i) {
    if (surface[i] == 0.0) continue;
    const double albedo = surface[i] == 1.0 ? label_texel(label_, column[i], row[i]) : 200.0;
    out.grey[std::size_t(i)] = float(albedo * e[i] + specular * highlight[i]);
  }
}

float Scene::room_texel(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& distance,
                        Eigen::Vector3d& point) const {
  const double tx = d.x() > 0 ? (room_half_m - o.x()) / d.x() : (d.x() < 0 ? (-room_half_m - o.x()) / d.x() : inf);
  const double ty = d.y() > 0 ? (room_half_m - o.y()) / d.y() : (d.y() < 0 ? (-room_half_m - o.y()) / d.y() : inf);
  const double tz = d.z() > 0 ? (room_height_m - o.z()) / d.z() : (d.z() < 0 ? -o.z() / d.z() : inf);
  distance = std::min({tx, ty, tz});
  point = o + distance * d;
  const auto texel = [&](int offset, int width, int row, int column) {
    return room_texels_[std::size_t(offset + row * width + column)];
  };
  if (distance == tz) {
    if (d.z() < 0) {
      return texel(0, floor_size, int(std::floor(point.y() / floor_texel_m)) & (floor_size - 1),
                   int(std::floor(point.x() / floor_texel_m)) & (floor_size - 1));
    }
    return texel(ceiling_texels_offset, ceiling_size, int(std::floor(point.y() / ceiling_texel_m)) & (ceiling_size - 1),
                 int(std::floor(point.x() / ceiling_texel_m)) & (ceiling_size - 1));
  }
  const double along = distance == tx ? point.y() + (d.x() > 0 ? 0.0 : 3.0) : point.x() + (d.y() > 0 ? 6.0 : 9.0);
  const int row = std::clamp(int((room_height_m - point.z()) / wall_texel_z_m), 0, wall_height - 1);
  return texel(wall_texels_offset, wall_width, row, int(std::floor(along / wall_texel_m)) & (wall_width - 1));
}

Scene::SolidBoxes Scene::solid_boxes(const WorldCamera& camera) const {
  const auto& k = camera.intrinsics;
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse();
  // The corners, edge midpoints and face centres of the bounding box (27 points, so that the
  // edges' bending under distortion stays inside); the whole image when one is behind the camera.
  const auto box_of = [&](const Eigen::Vector2d& xy, double rx, double ry, double z0, double z1) {
    double u0 = inf, v0 = inf, u1 = -inf, v1 = -inf;
    for (int i = 0; i < 27; ++i) {
      const Eigen::Vector3d point(xy.x() + rx * (i % 3 - 1), xy.y() + ry * (i / 3 % 3 - 1), z0 + 0.5 * (z1 - z0) * (i / 9));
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
  // The turned ellipse's extent along the world's x and y.
  const double a = object_.semi_axis_x_m, b = object_.semi_axis_y_m, c = cos_yaw_, s = sin_yaw_;
  const double rx = std::sqrt(a * a * c * c + b * b * s * s), ry = std::sqrt(a * a * s * s + b * b * c * c);
  const double z0 = object_.stand_height_m + lift_m_;
  return {box_of(object_xy_, rx, ry, z0, z0 + object_.height_m),
          box_of(stand_xy_, object_.stand_radius_m, object_.stand_radius_m, 0.0, object_.stand_height_m)};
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

// Compiled for AVX2 as well as the baseline, chosen at load time by the processor (GCC's and
// Clang's function multiversioning): eight rays at once where the processor has it.
ACTIVESENSE_VECTOR_CLONES void Scene::render_room_row(const Eigen::Vector3d& o, const RowRays& rays,
                                                     const std::uint8_t* lit, std::uint8_t* row, int begin, int end,
                                                     std::int32_t* scratch) const {
  // The same surfaces and texels as room_texel(), in single precision and without branches, so
  // that the compiler vectorises the first pass (the rays, their hits and each hit's index in
  // room_texels_ and in `lit`); the second looks the texels up. Positions in the room are below
  // 10 m, so float keeps them to a few micrometres, far under the 1 cm texel.
  const float ox = float(o.x()), oy = float(o.y()), oz = float(o.z());
  // The ray of pixel u: x c0 + (y c1 + c2 w) with x = (u - cx) / fx and the distortion's
  // w = 1 / (1 + k1 (x^2 + y^2)).
  const float c0x = float(rays.c0.x()), c0y = float(rays.c0.y()), c0z = float(rays.c0.z());
  const float ax = float(rays.y * rays.c1.x()), ay = float(rays.y * rays.c1.y()), az = float(rays.y * rays.c1.z());
  const float c2x = float(rays.c2.x()), c2y = float(rays.c2.y()), c2z = float(rays.c2.z());
  const float cx = float(rays.cx), inv_fx = float(rays.inv_fx), k1 = float(rays.k1), y2 = float(rays.y * rays.y);
  const float half = float(room_half_m), top = float(room_height_m);
  const int n = end - begin;
  std::int32_t* texel_at = scratch;      // the texel's index in room_texels_
  std::int32_t* lit_at = scratch + n;    // its surface's table in `lit`: floor, ceiling, the walls
  for (int i = 0; i < n; ++i) {          // at x = +5, -5, y = +5, -5 m
    const float x = (float(begin + i) - cx) * inv_fx, w = 1.0f / (1.0f + k1 * (x * x + y2));
    const float dx = x * c0x + ax + w * c2x, dy = x * c0y + ay + w * c2y, dz = x * c0z + az + w * c2z;
    // 1/0 is +-inf: a ray parallel to a pair of walls never meets them.
    const float tx = (std::copysign(half, dx) - ox) / dx;
    const float ty = (std::copysign(half, dy) - oy) / dy;
    const float tz = ((dz > 0.0f ? top : 0.0f) - oz) / dz;
    const float t = std::min(std::min(tx, ty), tz);
    const float px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
    const std::int32_t on_floor = ((floor_to_int(py * float(1.0 / floor_texel_m)) & (floor_size - 1)) * floor_size) +
                                  (floor_to_int(px * float(1.0 / floor_texel_m)) & (floor_size - 1));
    const std::int32_t on_ceiling =
        ceiling_texels_offset + (floor_to_int(py * float(1.0 / ceiling_texel_m)) & (ceiling_size - 1)) * ceiling_size +
        (floor_to_int(px * float(1.0 / ceiling_texel_m)) & (ceiling_size - 1));
    const bool x_wall = t == tx;
    const float along = x_wall ? py + (dx > 0.0f ? 0.0f : 3.0f) : px + (dy > 0.0f ? 6.0f : 9.0f);
    const std::int32_t wall_row =
        std::min(wall_height - 1, std::max(0, floor_to_int((top - pz) * float(1.0 / wall_texel_z_m))));
    const std::int32_t on_wall =
        wall_texels_offset + wall_row * wall_width + (floor_to_int(along * float(1.0 / wall_texel_m)) & (wall_width - 1));
    const bool flat = t == tz;  // the floor or the ceiling
    const bool below = dz < 0.0f;
    texel_at[i] = select(flat, select(below, on_floor, on_ceiling), on_wall);
    const std::int32_t wall_surface = select(x_wall, 3 - std::int32_t(dx > 0.0f), 5 - std::int32_t(dy > 0.0f));
    lit_at[i] = 256 * select(flat, std::int32_t(!below), wall_surface);
  }
  const std::uint8_t* texels = room_texels_.data();
  for (int i = 0; i < n; ++i) row[begin + i] = lit[lit_at[i] + texels[texel_at[i]]];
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
    const double e = light(centres[surface], normals[surface], centres[surface] + normals[surface], Occluders::none);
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
  // Bands of rows in parallel (cv::parallel_for_, each band with its own scratch): every pixel
  // is computed alike whatever the bands, so the image is the same for any thread count.
  const auto render_rows = [&](const cv::Range& rows) {
    std::vector<std::uint8_t> covered(std::size_t(k.width), 0);
    std::vector<std::int32_t> room_scratch(2 * std::size_t(k.width));
    ObjectRow object_pixels(std::size_t(boxes.object.width));
    for (int v = rows.start; v < rows.end; ++v) {
      std::uint8_t* row = out.ptr<std::uint8_t>(v);
      const RowRays rays{r.col(0), r.col(1), r.col(2), (v - k.cy) / k.fy, k.cx, 1.0 / k.fx, camera.distortion_k1};
      const bool object_row = in_rows(boxes.object, v), stand_row = in_rows(boxes.stand, v),
                 body_row = in_rows(body_box, v);
      int begin = k.width, end = 0;  // the span the three boxes cover in this row
      for (const auto& [box, holds] : {std::pair{boxes.object, object_row}, std::pair{boxes.stand, stand_row},
                                       std::pair{body_box, body_row}}) {
        if (holds) begin = std::min(begin, box.x), end = std::max(end, box.br().x);
      }
      if (object_row) render_object_row(o, rays, boxes.object.x, boxes.object.br().x, at_object.data(), object_pixels);
      for (int u = begin; u < end; ++u) {
        const std::size_t i = std::size_t(u - boxes.object.x);
        const bool on_object = object_row && in_columns(boxes.object, u) && object_pixels.surface[i] != 0.0;
        double t = on_object ? object_pixels.t[i] : inf;
        const bool stand_column = stand_row && in_columns(boxes.stand, u);
        const bool body_column = body_row && in_columns(body_box, u);
        covered[std::size_t(u)] = 1;
        if (stand_column || body_column) {
          const Eigen::Vector3d d = rays.at(u);
          SolidHit stand;
          const bool on_stand = stand_column && hit_stand(o, d, stand) && (!on_object || stand.t < t);
          if (on_stand) t = stand.t;
          Eigen::Vector3d normal;
          if (const BodyBox* body = body_column ? hit_bodies(bodies, o, d, t, normal, &per_body, u, v) : nullptr) {
            row[u] = cv::saturate_cast<std::uint8_t>(gain * body->albedo * light(o + t * d, normal, o, Occluders::none));
            continue;
          }
          if (on_stand) {
            row[u] = cv::saturate_cast<std::uint8_t>(gain * shade_stand(stand, o + stand.t * d, o));
            continue;
          }
        }
        if (on_object) {
          row[u] = cv::saturate_cast<std::uint8_t>(gain * object_pixels.grey[i]);
        } else {
          covered[std::size_t(u)] = 0;
        }
      }
      // The room: before the span, the runs in it that no solid or body covers, after it.
      render_room_row(o, rays, lit.data(), row, 0, std::min(begin, k.width), room_scratch.data());
      for (int u = begin; u < end;) {
        if (covered[std::size_t(u)]) {
          ++u;
          continue;
        }
        int run_end = u;
        while (run_end < end && !covered[std::size_t(run_end)]) ++run_end;
        render_room_row(o, rays, lit.data(), row, u, run_end, room_scratch.data());
        u = run_end;
      }
      render_room_row(o, rays, lit.data(), row, std::max(end, begin), k.width, room_scratch.data());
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
  };
  cv::parallel_for_(cv::Range(0, k.height), render_rows, 8.0);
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
