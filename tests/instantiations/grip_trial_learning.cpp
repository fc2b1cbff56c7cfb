// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/grip/trial_learning.hpp"

template struct activesense::grip::TrialLearningParameters<float>;
template struct activesense::grip::TrialLearningParameters<double>;
