// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/grip/kernel_q.hpp"

template struct activesense::grip::ThetaSample<float>;
template struct activesense::grip::ThetaSample<double>;
template struct activesense::grip::KernelParameters<float>;
template struct activesense::grip::KernelParameters<double>;
template struct activesense::grip::Estimate<float>;
template struct activesense::grip::Estimate<double>;
template struct activesense::grip::KernelSums<float>;
template struct activesense::grip::KernelSums<double>;
template class activesense::grip::KernelRegression<float>;
template class activesense::grip::KernelRegression<double>;
