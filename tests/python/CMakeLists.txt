# The Python package's tests (pytest, label python): each binding against the C++ result on the
# same input (python_reference, examples/track_sequence), bad input raising, and the package
# importable from the build tree and from an installed prefix.
add_executable(python_reference python_reference.cpp)
target_link_libraries(python_reference PRIVATE activesense activesense_project_options)

set(_python_test_environment
  "PYTHONPATH=${ACTIVESENSE_PYTHON_BUILD_DIR}"
  "ACTIVESENSE_PYTHON_REFERENCE=$<TARGET_FILE:python_reference>"
  "ACTIVESENSE_DATA_DIR=${ACTIVESENSE_DATA_DIR}"
  "ACTIVESENSE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
if(TARGET track_sequence)
  list(APPEND _python_test_environment "ACTIVESENSE_TRACK_SEQUENCE=$<TARGET_FILE:track_sequence>")
endif()

set(_python_test_files test_package test_core test_geometry test_vision test_estimation test_zoom test_grip
                       test_classify test_plot_figures)
if(TARGET activesense_sim)
  list(APPEND _python_test_files test_sim)
endif()
foreach(test_file IN LISTS _python_test_files)
  # -p no:cacheprovider: pytest writes nothing into the source tree.
  add_test(NAME "python: ${test_file}.py"
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/${test_file}.py"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties("python: ${test_file}.py" PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "${_python_test_environment}")
endforeach()

# The tracking example runs on real frames and writes its plot (matplotlib's Agg backend).
if(ACTIVESENSE_DATA_DIR AND EXISTS "${ACTIVESENSE_DATA_DIR}/visp-mire2")
  add_test(NAME "python: examples/python/track_folder.py on visp-mire2"
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/track_folder.py"
                   "${ACTIVESENSE_DATA_DIR}/visp-mire2" --init 184,165,32,32
                   --plot "${CMAKE_CURRENT_BINARY_DIR}/track_folder.png")
  set_tests_properties("python: examples/python/track_folder.py on visp-mire2" PROPERTIES LABELS python
                       TIMEOUT 300 ENVIRONMENT "${_python_test_environment}")
endif()

if(ACTIVESENSE_INSTALL)
  add_test(NAME "python: import activesense after cmake --install to a prefix"
           COMMAND "${CMAKE_COMMAND}" "-DACTIVESENSE_BINARY_DIR=${PROJECT_BINARY_DIR}"
                   "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed"
                   "-DPYTHON=${Python3_EXECUTABLE}" "-DPACKAGE_DIR=${ACTIVESENSE_PYTHON_INSTALL_DIR}"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/run_installed_import.cmake")
  set_tests_properties("python: import activesense after cmake --install to a prefix" PROPERTIES
                       LABELS "python;consumer" TIMEOUT 300)
endif()
