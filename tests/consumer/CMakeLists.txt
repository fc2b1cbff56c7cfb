# Package-consumer tests: a tiny outside project uses ActiveSense, once through an installed
# package (find_package) and once through add_subdirectory.
get_property(_activesense_components GLOBAL PROPERTY ACTIVESENSE_COMPONENTS)
string(REPLACE ";" "," _activesense_components "${_activesense_components}")
set(_consumer_common
  -DACTIVESENSE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DACTIVESENSE_BINARY_DIR=${PROJECT_BINARY_DIR}
  -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
  -DCONSUMER_COMPONENTS=${_activesense_components}
  -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
  -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})

if(ACTIVESENSE_INSTALL)
  add_test(NAME "consumer: find_package from an installed prefix"
           COMMAND ${CMAKE_COMMAND} ${_consumer_common} -DMODE=package
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
endif()
add_test(NAME "consumer: add_subdirectory builds only the library"
         COMMAND ${CMAKE_COMMAND} ${_consumer_common} -DMODE=subdirectory
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/subdirectory
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties("consumer: add_subdirectory builds only the library" PROPERTIES TIMEOUT 600 LABELS consumer)
if(ACTIVESENSE_INSTALL)
  set_tests_properties("consumer: find_package from an installed prefix" PROPERTIES TIMEOUT 600 LABELS consumer)
endif()
