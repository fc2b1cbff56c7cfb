// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/geometry/stereo_head.hpp"

template struct activesense::geometry::HeadJointState<float>;
template struct activesense::geometry::HeadJointState<double>;
template struct activesense::geometry::HeadJointLimits<float>;
template struct activesense::geometry::HeadJointLimits<double>;
template struct activesense::geometry::Fixation<float>;
template struct activesense::geometry::Fixation<double>;
template class activesense::geometry::StereoHead<float>;
template class activesense::geometry::StereoHead<double>;
