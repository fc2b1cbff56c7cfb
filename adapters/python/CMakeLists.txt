# The Python package `activesense` (pybind11): one extension module, activesense._activesense,
# whose submodules mirror the C++ namespaces; one source file per submodule, so that they compile
# in parallel and a change recompiles only its own. Not a CMake component: it is consumed from
# Python, not by find_package.
#
# Build tree: ${PROJECT_BINARY_DIR}/python holds the package (PYTHONPATH=<build>/python).
# Install: ACTIVESENSE_PYTHON_INSTALL_DIR under the prefix, by default the interpreter's
# lib/python3.X/dist-packages (on Debian's sys.path for the prefixes /usr/local and /usr).
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
set(_activesense_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(_activesense_python_default ${PROJECT_IS_TOP_LEVEL})
endif()
option(ACTIVESENSE_BUILD_PYTHON "Build the Python package activesense (needs pybind11 and Python 3)"
       ${_activesense_python_default})
if(NOT ACTIVESENSE_BUILD_PYTHON)
  return()
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "ACTIVESENSE_BUILD_PYTHON=ON needs Python 3 (Development.Module) and pybind11 "
                      "(Debian: python3-dev pybind11-dev)")
endif()

set(ACTIVESENSE_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "Where the package activesense is installed, relative to the install prefix")
set(ACTIVESENSE_PYTHON_BUILD_DIR "${PROJECT_BINARY_DIR}/python" CACHE INTERNAL
    "The build tree's package folder (PYTHONPATH)")

set(_activesense_python_sources
  src/module.cpp src/bind_core.cpp src/bind_geometry.cpp src/bind_vision.cpp src/bind_estimation.cpp
  src/bind_zoom.cpp src/bind_grip.cpp src/bind_classify.cpp)
if(TARGET activesense_sim)
  list(APPEND _activesense_python_sources src/bind_sim.cpp)  # hw, sim and task
endif()
# NO_EXTRAS: no link-time optimisation (it re-optimises every source at each link).
pybind11_add_module(activesense_python MODULE NO_EXTRAS ${_activesense_python_sources})
target_link_libraries(activesense_python PRIVATE activesense activesense_project_options)
if(TARGET activesense_sim)
  # The static sim library goes into a shared module: its code must be position independent.
  set_property(TARGET activesense_sim PROPERTY POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(activesense_python PRIVATE activesense_sim)
  # Only the module's source needs to know (the others' flags, and their objects, stay the same).
  set_source_files_properties(src/module.cpp PROPERTIES COMPILE_DEFINITIONS ACTIVESENSE_PYTHON_SIM)
endif()
# pybind11's Eigen type casters hold a default-constructed (uninitialised) fixed-size Eigen value
# until they load the argument; GCC 12's flow analysis reports it as maybe-uninitialized in every
# function taking a fixed-size matrix. Off for the bindings only; the library's own code keeps it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(activesense_python PRIVATE -Wno-maybe-uninitialized)
endif()
set_target_properties(activesense_python PROPERTIES
  OUTPUT_NAME _activesense
  LIBRARY_OUTPUT_DIRECTORY "${ACTIVESENSE_PYTHON_BUILD_DIR}/activesense")
message(STATUS "ActiveSense: Python package for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

# The pure-Python part of the package beside the extension, in the build tree and installed.
set(_activesense_python_files activesense/__init__.py)
foreach(file IN LISTS _activesense_python_files)
  configure_file(${file} "${ACTIVESENSE_PYTHON_BUILD_DIR}/${file}" COPYONLY)
endforeach()

if(ACTIVESENSE_INSTALL)
  install(TARGETS activesense_python LIBRARY DESTINATION "${ACTIVESENSE_PYTHON_INSTALL_DIR}/activesense"
          COMPONENT python)
  install(FILES ${_activesense_python_files} DESTINATION "${ACTIVESENSE_PYTHON_INSTALL_DIR}/activesense"
          COMPONENT python)
endif()
