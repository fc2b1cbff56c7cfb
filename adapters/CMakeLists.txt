# Device adapters: each a small compiled library and a CMake component of the ActiveSense
# package, declared with activesense_add_component() from cmake/ActiveSenseComponents.cmake.
include(ActiveSenseComponents)
add_subdirectory(sim)
add_subdirectory(replay)
add_subdirectory(serial)
add_subdirectory(ptu)
add_subdirectory(dynamixel)
add_subdirectory(head)
add_subdirectory(v4l2)
add_subdirectory(ros)
add_subdirectory(python)  # the Python package (pybind11), after the components it binds
