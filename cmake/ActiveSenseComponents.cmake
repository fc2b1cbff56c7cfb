# activesense_add_component(<name> SOURCES <files...> [PUBLIC_LINK <targets...>]
#                           [COMPONENTS <other components...>]
#                           [DEPENDENCIES "<find_dependency arguments>" ...])
#
# Declares an adapter as a compiled library activesense_<name> (ActiveSense::<name>), with its
# public headers under adapters/<name>/include, its own export set installed as
# ActiveSense-<name>.cmake, and registers it as a component of the ActiveSense package:
#   find_package(ActiveSense CONFIG REQUIRED COMPONENTS <name>)
# COMPONENTS are other ActiveSense components this one links (their files are loaded first);
# DEPENDENCIES are lines for find_dependency() that the component's file runs before its targets.
function(activesense_add_component name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;PUBLIC_LINK;COMPONENTS;DEPENDENCIES")
  set(target activesense_${name})
  add_library(${target} ${arg_SOURCES})
  add_library(ActiveSense::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME activesense_${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  list(TRANSFORM arg_COMPONENTS PREPEND activesense_ OUTPUT_VARIABLE component_targets)
  target_link_libraries(${target} PUBLIC activesense ${component_targets} ${arg_PUBLIC_LINK}
                                  PRIVATE $<BUILD_INTERFACE:activesense_project_options>)
  set_property(GLOBAL APPEND PROPERTY ACTIVESENSE_COMPONENTS ${name})

  if(ACTIVESENSE_INSTALL)
    install(DIRECTORY include/ DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" FILES_MATCHING PATTERN "*.hpp")
    install(TARGETS ${target} EXPORT ActiveSense-${name}-targets
            ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
            LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
    install(EXPORT ActiveSense-${name}-targets NAMESPACE ActiveSense::
            DESTINATION "${ACTIVESENSE_CMAKE_INSTALL_DIR}")
    set(content "include(CMakeFindDependencyMacro)\n")
    foreach(component IN LISTS arg_COMPONENTS)
      string(APPEND content "if(NOT TARGET ActiveSense::${component})\n"
                            "  include(\"\${CMAKE_CURRENT_LIST_DIR}/ActiveSense-${component}.cmake\")\n"
                            "endif()\n")
    endforeach()
    foreach(dependency IN LISTS arg_DEPENDENCIES)
      string(APPEND content "find_dependency(${dependency})\n")
    endforeach()
    string(APPEND content "include(\"\${CMAKE_CURRENT_LIST_DIR}/ActiveSense-${name}-targets.cmake\")\n")
    file(GENERATE OUTPUT "${PROJECT_BINARY_DIR}/ActiveSense-${name}.cmake" CONTENT "${content}")
    install(FILES "${PROJECT_BINARY_DIR}/ActiveSense-${name}.cmake" DESTINATION "${ACTIVESENSE_CMAKE_INSTALL_DIR}")
  endif()
endfunction()
