# cmake -DMODE=package|subdirectory -DWORK_DIR=... -DACTIVESENSE_SOURCE_DIR=... -DACTIVESENSE_BINARY_DIR=...
#       -DCONSUMER_SOURCE_DIR=... [-DCONSUMER_COMPONENTS=a,b] -P run_consumer.cmake
# Installs ActiveSense into a temporary prefix (package mode), configures, builds and runs the
# consumer project; any failing step fails the test with the step's output.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test (${MODE}): ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
string(REPLACE "," ";" components "${CONSUMER_COMPONENTS}")
set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${build}" -G "${CMAKE_GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DCONSUMER_MODE=${MODE}"
    "-DCONSUMER_COMPONENTS=${CONSUMER_COMPONENTS}" -DCMAKE_BUILD_TYPE=Release)
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()

if(MODE STREQUAL "package")
  run_step("install into ${prefix}" "${CMAKE_COMMAND}" --install "${ACTIVESENSE_BINARY_DIR}" --prefix "${prefix}")
  foreach(expected include/activesense/activesense.hpp include/activesense/version.hpp
                   lib/cmake/ActiveSense/ActiveSenseConfig.cmake
                   lib/cmake/ActiveSense/ActiveSenseConfigVersion.cmake
                   lib/cmake/ActiveSense/ActiveSenseTargets.cmake)
    if(NOT EXISTS "${prefix}/${expected}")
      message(FATAL_ERROR "consumer test: the install did not create ${expected}")
    endif()
  endforeach()
  foreach(component IN LISTS components)
    if(NOT EXISTS "${prefix}/lib/cmake/ActiveSense/ActiveSense-${component}.cmake")
      message(FATAL_ERROR "consumer test: the install did not create the '${component}' component")
    endif()
  endforeach()
  list(APPEND configure_args "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
  # pkg-config: the headers' flags from the installed activesense.pc, a unit compiled with them.
  set(ENV{PKG_CONFIG_PATH} "${prefix}/share/pkgconfig")
  execute_process(COMMAND pkg-config --cflags activesense RESULT_VARIABLE rc OUTPUT_VARIABLE cflags
                  ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0 OR NOT cflags MATCHES "-I${prefix}/share/pkgconfig/../../include")
    message(FATAL_ERROR "consumer test: pkg-config --cflags activesense gave '${cflags}' (${rc}): ${err}")
  endif()
  separate_arguments(cflags UNIX_COMMAND "${cflags}")
  file(WRITE "${WORK_DIR}/pkg_config.cpp"
       "#include \"activesense/geometry/triangulation.hpp\"\n#include \"activesense/version.hpp\"\n"
       "int main() { return activesense::version.major == ACTIVESENSE_VERSION_MAJOR ? 0 : 1; }\n")
  run_step("compile with pkg-config's flags" "${CMAKE_CXX_COMPILER}" -std=c++17 ${cflags} -fsyntax-only "${WORK_DIR}/pkg_config.cpp")
elseif(MODE STREQUAL "subdirectory")
  list(APPEND configure_args "-DACTIVESENSE_SOURCE_DIR=${ACTIVESENSE_SOURCE_DIR}")
else()
  message(FATAL_ERROR "consumer test: MODE must be package or subdirectory, got '${MODE}'")
endif()

run_step("configure the consumer" "${CMAKE_COMMAND}" ${configure_args})
run_step("build the consumer" "${CMAKE_COMMAND}" --build "${build}")
run_step("run the consumer" "${build}/consumer")
