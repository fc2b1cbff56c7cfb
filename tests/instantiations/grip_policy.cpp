// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/grip/policy.hpp"

template struct activesense::grip::GripState<float>;
template struct activesense::grip::GripState<double>;
template class activesense::grip::ActionValueFunction<float>;
template class activesense::grip::ActionValueFunction<double>;
template struct activesense::grip::PolicyParameters<float>;
template struct activesense::grip::PolicyParameters<double>;
template struct activesense::grip::Decision<float>;
template struct activesense::grip::Decision<double>;
template class activesense::grip::GripPolicy<float>;
template class activesense::grip::GripPolicy<double>;
