// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/grip/monte_carlo.hpp"

template struct activesense::grip::GripStep<float>;
template struct activesense::grip::GripStep<double>;
template struct activesense::grip::StateActionValue<float>;
template struct activesense::grip::StateActionValue<double>;
template struct activesense::grip::LearnerParameters<float>;
template struct activesense::grip::LearnerParameters<double>;
template struct activesense::grip::BandwidthScore<float>;
template struct activesense::grip::BandwidthScore<double>;
template class activesense::grip::MonteCarloLearner<float>;
template class activesense::grip::MonteCarloLearner<double>;
