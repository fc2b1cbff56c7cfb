# Install rules and the package config: find_package(ActiveSense CONFIG REQUIRED [COMPONENTS ...]).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        FILES_MATCHING PATTERN "*.hpp")
install(TARGETS activesense EXPORT ActiveSenseTargets)
install(EXPORT ActiveSenseTargets NAMESPACE ActiveSense:: DESTINATION "${ACTIVESENSE_CMAKE_INSTALL_DIR}")

get_property(ACTIVESENSE_COMPONENTS GLOBAL PROPERTY ACTIVESENSE_COMPONENTS)
configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/ActiveSenseConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/ActiveSenseConfig.cmake"
  INSTALL_DESTINATION "${ACTIVESENSE_CMAKE_INSTALL_DIR}")

# The header-only part is architecture independent; compiled components are not.
if(ACTIVESENSE_COMPONENTS)
  set(_activesense_arch_independent "")
else()
  set(_activesense_arch_independent ARCH_INDEPENDENT)
endif()
# Before 1.0 a minor version may break the interface: find_package(ActiveSense 0.1) takes 0.1.x only.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/ActiveSenseConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion ${_activesense_arch_independent})

install(FILES "${PROJECT_BINARY_DIR}/ActiveSenseConfig.cmake"
              "${PROJECT_BINARY_DIR}/ActiveSenseConfigVersion.cmake"
        DESTINATION "${ACTIVESENSE_CMAKE_INSTALL_DIR}")

# pkg-config (`pkg-config --cflags activesense`), for builds without CMake: the headers only.
configure_file("${PROJECT_SOURCE_DIR}/cmake/activesense.pc.in" "${PROJECT_BINARY_DIR}/activesense.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/activesense.pc" DESTINATION "${CMAKE_INSTALL_DATADIR}/pkgconfig")
