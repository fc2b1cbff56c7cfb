// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/estimation/constant_acceleration.hpp"

template struct activesense::estimation::ConstantAccelerationModel<float>;
template struct activesense::estimation::ConstantAccelerationModel<double>;
