// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/core/monotone_cubic.hpp"

template class activesense::core::MonotoneCubic<float>;
template class activesense::core::MonotoneCubic<double>;
