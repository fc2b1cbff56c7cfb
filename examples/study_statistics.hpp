// The statistics grip_experiment reports: percentiles, mean and standard deviation, and 95 %
// cluster bootstrap confidence intervals (percentile method, a fixed seed: the same interval for
// the same data). Non-finite values are "not measured" and left out. Only grip_experiment includes it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace study {

inline constexpr double not_measured = std::numeric_limits<double>::quiet_NaN();

/// The finite values of `v`.
inline std::vector<double> finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (const double x : v) {
    if (std::isfinite(x)) out.push_back(x);
  }
  return out;
}

/// The q-quantile (q in [0, 1]) of the finite values of `v`, linearly interpolated between order
/// statistics; not_measured when there are none.
inline double percentile(std::vector<double> v, double q) {
  v = finite(v);
  if (v.empty()) return not_measured;
  std::sort(v.begin(), v.end());
  const double at = q * double(v.size() - 1);
  const std::size_t i = std::size_t(at);
  return i + 1 < v.size() ? v[i] + (at - double(i)) * (v[i + 1] - v[i]) : v.back();
}

struct MeanSd {
  double mean = not_measured, sd = not_measured;
  int n = 0;
};

/// The mean and the sample standard deviation (0 for one value) of the finite values of `v`.
inline MeanSd mean_sd(const std::vector<double>& v) {
  MeanSd m;
  double s = 0.0, s2 = 0.0;
  for (const double x : finite(v)) {
    s += x;
    s2 += x * x;
    ++m.n;
  }
  if (m.n == 0) return m;
  m.mean = s / m.n;
  m.sd = m.n > 1 ? std::sqrt(std::max(0.0, (s2 - s * s / m.n) / (m.n - 1))) : 0.0;
  return m;
}

inline std::vector<double> absolute(std::vector<double> v) {
  for (auto& x : v) x = std::abs(x);
  return v;
}

/// A 95 % interval; both ends not_measured when it could not be computed.
struct Interval {
  double low = not_measured, high = not_measured;
};

/// A cluster of samples that share what makes them alike (the runs of one series share its start).
template <typename Sample>
using Cluster = std::vector<Sample>;

/// The 95 % bootstrap interval of `statistic` (a function of a vector of samples returning a
/// double), resampling whole clusters with replacement within each stratum (each stratum keeps its
/// number of clusters; the strata are the parts of a design drawn apart, such as two arms with
/// their own series), `resamples` times from `seed`; the 2.5 and 97.5 percentiles of the
/// statistic's finite values.
template <typename Sample, typename Statistic>
Interval bootstrap_95(const std::vector<std::vector<Cluster<Sample>>>& strata, Statistic&& statistic,
                      std::uint64_t seed = 1, int resamples = 2000) {
  for (const auto& stratum : strata) {
    if (stratum.empty()) return {};
  }
  if (strata.empty()) return {};
  std::mt19937_64 rng(seed);
  std::vector<double> values;
  values.reserve(std::size_t(resamples));
  std::vector<Sample> resample;
  for (int b = 0; b < resamples; ++b) {
    resample.clear();
    for (const auto& stratum : strata) {
      std::uniform_int_distribution<std::size_t> pick(0, stratum.size() - 1);
      for (std::size_t k = 0; k < stratum.size(); ++k) {
        const auto& cluster = stratum[pick(rng)];
        resample.insert(resample.end(), cluster.begin(), cluster.end());
      }
    }
    values.push_back(statistic(resample));
  }
  return {percentile(values, 0.025), percentile(values, 0.975)};
}

/// What an interval says of a claim that a quantity is positive: "confirmed" when all of it is
/// above zero, "refuted" when all of it is below, "not decidable" otherwise, or when the data
/// are too few to say (`enough` false: an interval of a handful of runs is no evidence).
inline const char* verdict(const Interval& ci, bool enough) {
  if (!enough) return "not decidable";
  if (ci.low > 0.0) return "confirmed";
  if (ci.high < 0.0) return "refuted";
  return "not decidable";
}

}  // namespace study
