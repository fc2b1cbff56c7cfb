#include "activesense/activesense.hpp"

int odr_b_version_major();

int main() {
  // Both translation units include the umbrella header; linking them together fails on any
  // non-inline definition in a header. Both must also agree on the inline variables.
  return activesense::version.major == odr_b_version_major() ? 0 : 1;
}
