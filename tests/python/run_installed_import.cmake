# cmake -DACTIVESENSE_BINARY_DIR=... -DWORK_DIR=... -DPYTHON=... -DPACKAGE_DIR=<relative> -P run_installed_import.cmake
# Installs the install component `python` (the package alone) into a fresh prefix and imports
# activesense from there (PYTHONPATH set to the prefix's package folder only): the installed
# package must be complete and must be the one imported.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${ACTIVESENSE_BINARY_DIR}" --component python --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}):\n${err}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${prefix}/${PACKAGE_DIR}" --
                        "${PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/check_installed_import.py" "${prefix}"
                WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import from ${prefix}/${PACKAGE_DIR} failed (${rc}):\n${out}\n${err}")
endif()
message(STATUS "${out}")
