// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/zoom/criterion.hpp"

template struct activesense::zoom::CaseGains<float>;
template struct activesense::zoom::CaseGains<double>;
template struct activesense::zoom::ClassifierWeight<float>;
template struct activesense::zoom::ClassifierWeight<double>;
// Function templates no float code calls (the planner computes its gains itself).
template activesense::core::ScalarResult<float> activesense::zoom::information_gain<float, 4>(
    const Eigen::Matrix<float, 4, 4>&, const Eigen::Matrix<float, 4, 4>&);
template activesense::core::ScalarResult<float> activesense::zoom::information_gain<float, 2>(
    const Eigen::Matrix<float, 2, 2>&, const Eigen::Matrix<float, 2, 2>&);
