#include "activesense/activesense.hpp"

int odr_b_version_major() { return activesense::version.major; }
