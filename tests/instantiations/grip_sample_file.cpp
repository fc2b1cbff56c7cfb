// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/grip/sample_file.hpp"

// The file functions for a float learner, which no test saves or loads.
template void activesense::grip::save_learner<float>(const activesense::grip::MonteCarloLearner<float>&,
                                                     const std::string&);
template activesense::grip::MonteCarloLearner<float> activesense::grip::load_learner<float>(const std::string&);
