# cmake -DSOURCE_DIR=... -P check_version.cmake: package.xml must carry the version of
# include/activesense/version.hpp, the one place the version is kept.
file(STRINGS "${SOURCE_DIR}/include/activesense/version.hpp" lines REGEX "#define ACTIVESENSE_VERSION_")
foreach(part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*#define ACTIVESENSE_VERSION_${part} ([0-9]+).*" "\\1" ${part} "${lines}")
endforeach()
file(READ "${SOURCE_DIR}/package.xml" xml)
string(REGEX MATCH "<version>([^<]*)</version>" _ "${xml}")
if(NOT CMAKE_MATCH_1 STREQUAL "${MAJOR}.${MINOR}.${PATCH}")
  message(FATAL_ERROR "package.xml says ${CMAKE_MATCH_1}, version.hpp says ${MAJOR}.${MINOR}.${PATCH}")
endif()
