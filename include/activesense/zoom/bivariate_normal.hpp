#pragma once
/// \file
/// The bivariate normal distribution function and rectangle probabilities, accurate to double
/// precision for any correlation, after Genz (2004, "Numerical computation of rectangular
/// bivariate and trivariate normal and t probabilities", Statistics and Computing 14), with
/// 20-point Gauss-Legendre quadrature:
/// - |rho| < 0.925: Phi2 = Phi(h) Phi(k) + 1/(2 pi) int_0^asin(rho)
///   exp(-(h^2 + k^2 - 2 h k sin t) / (2 cos^2 t)) dt (Sheppard's formula);
/// - |rho| >= 0.925: Drezner and Wesolowsky's substitution with Genz's asymptotic correction,
///   which stays accurate as rho -> 1.
/// The visibility weights of eq. (5) need it at correlations up to 0.9998 (the two cameras'
/// vertical image coordinates share the tilt). Tested against direct quadrature to 1e-10.

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/quadrature/gauss.hpp>

#include "activesense/core/angles.hpp"

namespace activesense::zoom {

/// Phi(x), the standard normal distribution function.
template <typename Scalar>
Scalar normal_cdf(Scalar x) {
  return Scalar(0.5) * std::erfc(-x / std::sqrt(Scalar(2)));
}

namespace detail {

// Genz's BVNU for |rho| >= 0.925: P(X > h, Y > k).
template <typename Scalar>
Scalar upper_bivariate_high_correlation(Scalar h, Scalar k, Scalar rho) {
  using Rule = boost::math::quadrature::gauss<Scalar, 20>;
  const Scalar tp = core::two_pi<Scalar>;
  Scalar hk = h * k, bvn = Scalar(0);
  if (rho < Scalar(0)) {
    k = -k;
    hk = -hk;
  }
  const Scalar as = (Scalar(1) - rho) * (Scalar(1) + rho);
  Scalar a = std::sqrt(as);
  const Scalar bs = (h - k) * (h - k);
  const Scalar c = (Scalar(4) - hk) / Scalar(8), d = (Scalar(12) - hk) / Scalar(80);
  const Scalar asr = -(bs / as + hk) / Scalar(2);
  if (asr > Scalar(-100)) {
    bvn = a * std::exp(asr) * (Scalar(1) - c * (bs - as) * (Scalar(1) - d * bs) / Scalar(3) + c * d * as * as);
  }
  if (hk > Scalar(-100)) {
    const Scalar b = std::sqrt(bs);
    const Scalar sp = std::sqrt(tp) * normal_cdf(-b / a);
    bvn -= std::exp(-hk / Scalar(2)) * sp * b * (Scalar(1) - c * bs * (Scalar(1) - d * bs) / Scalar(3));
  }
  a /= Scalar(2);
  Scalar sum = Scalar(0);
  const auto& nodes = Rule::abscissa();
  const auto& weights = Rule::weights();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (Scalar sign : {Scalar(-1), Scalar(1)}) {
      const Scalar t = Scalar(1) + sign * nodes[i];  // the rule on [0, 2]
      const Scalar xs = (a * t) * (a * t);
      const Scalar asr_i = -(bs / xs + hk) / Scalar(2);
      if (!(asr_i > Scalar(-100))) continue;
      const Scalar sp = Scalar(1) + c * xs * (Scalar(1) + Scalar(5) * d * xs);
      const Scalar rs = std::sqrt(Scalar(1) - xs);
      const Scalar ep = std::exp(-(hk / Scalar(2)) * xs / ((Scalar(1) + rs) * (Scalar(1) + rs))) / rs;
      sum += weights[i] * std::exp(asr_i) * (sp - ep);
    }
  }
  bvn = (a * sum - bvn) / tp;
  if (rho > Scalar(0)) return bvn + normal_cdf(-std::max(h, k));
  if (h >= k) return -bvn;
  const Scalar l = h < Scalar(0) ? normal_cdf(k) - normal_cdf(h) : normal_cdf(-h) - normal_cdf(-k);
  return l - bvn;
}

}  // namespace detail

/// Phi2(h, k; rho) = P(X <= h, Y <= k) for standard normals X, Y with correlation rho in
/// [-1, 1]. Infinite bounds are allowed; NaN input gives NaN.
template <typename Scalar>
Scalar bivariate_normal_cdf(Scalar h, Scalar k, Scalar rho) {
  if (std::isnan(h) || std::isnan(k) || std::isnan(rho)) return std::numeric_limits<Scalar>::quiet_NaN();
  // Beyond 8.5 standard deviations Phi differs from 0 or 1 by less than 1e-17.
  const Scalar far = Scalar(8.5);
  if (h < -far || k < -far) return Scalar(0);
  if (h > far) return normal_cdf(k);
  if (k > far) return normal_cdf(h);
  rho = std::clamp(rho, Scalar(-1), Scalar(1));
  // Degenerate correlations: X = Y or X = -Y. Inclusive: in float 1 - 1e-15 is 1, and rho = +-1
  // must not reach the quadrature below, which divides by 1 - rho^2 (NaN where h = k).
  if (rho >= Scalar(1) - Scalar(1e-15)) return std::min(normal_cdf(h), normal_cdf(k));
  if (rho <= Scalar(-1) + Scalar(1e-15)) return std::max(Scalar(0), normal_cdf(h) + normal_cdf(k) - Scalar(1));
  Scalar p;
  if (std::abs(rho) < Scalar(0.925)) {
    const Scalar hk = h * k, hh_kk = (h * h + k * k) / Scalar(2);
    const auto integrand = [&](Scalar t) {
      const Scalar sin_t = std::sin(t);
      return std::exp((hk * sin_t - hh_kk) / (Scalar(1) - sin_t * sin_t));
    };
    const Scalar integral = boost::math::quadrature::gauss<Scalar, 20>::integrate(integrand, Scalar(0), std::asin(rho));
    p = normal_cdf(h) * normal_cdf(k) + integral / core::two_pi<Scalar>;
  } else {
    p = detail::upper_bivariate_high_correlation(-h, -k, rho);  // P(X <= h, Y <= k) = P(-X >= -h, -Y >= -k)
  }
  return std::clamp(p, Scalar(0), Scalar(1));
}

/// P(a1 <= X <= b1, a2 <= Y <= b2) for standard normals with correlation rho, by inclusion-
/// exclusion of four distribution values. Bounds may be infinite; an empty interval gives 0.
template <typename Scalar>
Scalar bivariate_normal_rectangle(Scalar a1, Scalar b1, Scalar a2, Scalar b2, Scalar rho) {
  if (!(a1 < b1) || !(a2 < b2)) return Scalar(0);
  const Scalar p = bivariate_normal_cdf(b1, b2, rho) - bivariate_normal_cdf(a1, b2, rho) -
                   bivariate_normal_cdf(b1, a2, rho) + bivariate_normal_cdf(a1, a2, rho);
  return std::clamp(p, Scalar(0), Scalar(1));
}

}  // namespace activesense::zoom
