// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/estimation/ekf.hpp"

template struct activesense::estimation::UpdateResult<float>;
template struct activesense::estimation::UpdateResult<double>;
template struct activesense::estimation::HypotheticalPosterior<float, 4>;
template struct activesense::estimation::HypotheticalPosterior<double, 4>;
template struct activesense::estimation::HypotheticalPosterior<float, 9>;
template struct activesense::estimation::HypotheticalPosterior<double, 9>;
template class activesense::estimation::ExtendedKalmanFilter<float, 4>;
template class activesense::estimation::ExtendedKalmanFilter<double, 4>;
template class activesense::estimation::ExtendedKalmanFilter<float, 9>;
template class activesense::estimation::ExtendedKalmanFilter<double, 9>;
// The hypothetical posterior, a member template, in float (no test computes it there), for the
// target filter's measurements: both cameras, one camera, a full-width H.
template activesense::estimation::HypotheticalPosterior<float, 9>
activesense::estimation::ExtendedKalmanFilter<float, 9>::hypothetical_posterior<4, 3>(
    const Eigen::Matrix<float, 4, 3>&, const Eigen::Matrix<float, 4, 4>&) const;
template activesense::estimation::HypotheticalPosterior<float, 9>
activesense::estimation::ExtendedKalmanFilter<float, 9>::hypothetical_posterior<2, 3>(
    const Eigen::Matrix<float, 2, 3>&, const Eigen::Matrix<float, 2, 2>&) const;
template activesense::estimation::HypotheticalPosterior<float, 9>
activesense::estimation::ExtendedKalmanFilter<float, 9>::hypothetical_posterior<4, 9>(
    const Eigen::Matrix<float, 4, 9>&, const Eigen::Matrix<float, 4, 4>&) const;
