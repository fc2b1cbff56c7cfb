#include <activesense/activesense.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const double wrapped = activesense::core::wrap_pi(3.0 * activesense::core::pi<double>);
  const Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 4.0;
  const auto log_det = activesense::core::log_det_spd(covariance);
  const bool ok = std::abs(wrapped - activesense::core::pi<double>) < 1e-12 && log_det.ok() &&
                  std::abs(log_det.value - 3.0 * std::log(4.0)) < 1e-12;
  std::printf("ActiveSense %d.%d.%d consumer: %s\n", activesense::version.major,
              activesense::version.minor, activesense::version.patch, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
