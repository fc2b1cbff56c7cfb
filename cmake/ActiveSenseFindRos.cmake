# activesense_find_ros(<prefix> <packages...>): finds Debian's ROS 1 packages (roscpp first: the
# others' configs require it) and sets <prefix>_FOUND, and when found <prefix>_INCLUDE_DIRS and
# <prefix>_LIBRARIES (absolute paths and -l flags, deduplicated; cv_bridge's -lopencv_* left out:
# a target links the OpenCV modules it needs). <prefix>_MISSING names the first package not found.
# Used by the ros component and by the bag reader's fuzz target (tests/fuzz), which compiles the
# reader's sources itself where the ros component is not built.
macro(activesense_find_ros prefix)
  # ROS's CMake configs (catkin) run Python helpers that need Debian's python3 with its ROS
  # modules; a python3 earlier on PATH (pyenv, a virtualenv) lacks them, so point them at it.
  if(EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  # catkin turns BUILD_SHARED_LIBS on in the cache unless it is defined: keep the project's default.
  if(NOT DEFINED CACHE{BUILD_SHARED_LIBS})
    set(BUILD_SHARED_LIBS OFF CACHE BOOL "Build shared libraries")
  endif()
  set(${prefix}_FOUND TRUE)
  set(${prefix}_MISSING "")
  set(${prefix}_INCLUDE_DIRS "")
  set(${prefix}_LIBRARIES "")
  foreach(_activesense_package ${ARGN})
    find_package(${_activesense_package} QUIET CONFIG)
    if(NOT ${_activesense_package}_FOUND)
      set(${prefix}_FOUND FALSE)
      set(${prefix}_MISSING ${_activesense_package})
      break()
    endif()
    list(APPEND ${prefix}_INCLUDE_DIRS ${${_activesense_package}_INCLUDE_DIRS})
    list(APPEND ${prefix}_LIBRARIES ${${_activesense_package}_LIBRARIES})
  endforeach()
  list(REMOVE_DUPLICATES ${prefix}_INCLUDE_DIRS)
  list(REMOVE_DUPLICATES ${prefix}_LIBRARIES)
  list(FILTER ${prefix}_LIBRARIES EXCLUDE REGEX "^-lopencv_")
endmacro()
