find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 main, compiled once, shared by every module's test executable.
add_library(activesense_test_main STATIC test_main.cpp)
target_link_libraries(activesense_test_main PUBLIC Catch2::Catch2 activesense
                                            PRIVATE activesense_project_options)

# The library's unit tests: the header modules' and the sim, replay and device adapters'. scripts/test
# builds them in its sanitizer build only, where every one of them runs (the slow ones included),
# and turns them off in its Release build, which then builds and runs what the sanitizer build
# leaves out: the ROS component's tests, the Python package's, the programs' and the installed
# package's (compiling the unit tests twice cost 950 CPU-seconds of CI's time).
option(ACTIVESENSE_UNIT_TESTS "Build the unit tests of the library and its sim, replay and device adapters" ON)

# A module's test files compiled as one unit: the task and vision headers cost a minute of
# template instantiation per unit, paid once per module instead of once per file.
option(ACTIVESENSE_UNITY_TESTS "Compile each test module's files as one unit (OFF: quicker rebuilds of one file)" ON)

# activesense_add_test_module(<module> [SLOW] <sources...>): one executable per module (links
# faster than one per file), one source file per header, tests discovered into ctest. SLOW: the
# module has test cases tagged [slow] (whole training sessions, statistics over many runs,
# brute-force references: seconds in Release, tens of seconds under the sanitizers); they carry
# the ctest label `slow` (ctest -LE slow leaves them out, for a quick run).
function(activesense_add_test_module module)
  cmake_parse_arguments(PARSE_ARGV 1 arg "SLOW" "" "")
  add_executable(test_${module} ${arg_UNPARSED_ARGUMENTS})
  set_target_properties(test_${module} PROPERTIES UNITY_BUILD ${ACTIVESENSE_UNITY_TESTS})
  target_link_libraries(test_${module} PRIVATE activesense_test_main activesense_project_options)
  target_include_directories(test_${module} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_${module} PRIVATE
    ACTIVESENSE_DATA_DIR="${ACTIVESENSE_DATA_DIR}")
  # --warn NoTests: a ctest entry whose filter matches no test case fails instead of passing.
  if(arg_SLOW)
    catch_discover_tests(test_${module} TEST_PREFIX "${module}: " TEST_SPEC "~[slow]" EXTRA_ARGS --warn NoTests)
    catch_discover_tests(test_${module} TEST_PREFIX "${module}: " TEST_SPEC "[slow]" EXTRA_ARGS --warn NoTests
                         PROPERTIES LABELS slow)
  else()
    catch_discover_tests(test_${module} TEST_PREFIX "${module}: " EXTRA_ARGS --warn NoTests)
  endif()
endfunction()

if(ACTIVESENSE_UNIT_TESTS)
  activesense_add_test_module(classify
    classify/test_haar_wavelet.cpp
    classify/test_region_alignment.cpp
    classify/test_wavelet_classifier.cpp)

  activesense_add_test_module(core
    core/test_angles.cpp
    core/test_check.cpp
    core/test_error.cpp
    core/test_yaml_file.cpp
    core/test_gaussian.cpp
    core/test_monotone_cubic.cpp
    core/test_time.cpp)

  activesense_add_test_module(geometry
    geometry/test_camera_info_file.cpp
    geometry/test_intrinsics.cpp
    geometry/test_lens_distortion.cpp
    geometry/test_projection.cpp
    geometry/test_stereo_cameras.cpp
    geometry/test_stereo_head.cpp
    geometry/test_triangulation.cpp
    geometry/test_zoom_lens.cpp
    geometry/test_zoom_lens_file.cpp)
  # The distortion's test compares with cv::projectPoints and cv::undistortPoints.
  find_package(OpenCV 4 REQUIRED COMPONENTS calib3d)
  target_link_libraries(test_geometry PRIVATE opencv_calib3d)

  activesense_add_test_module(estimation
    estimation/test_consistency.cpp
    estimation/test_constant_acceleration.cpp
    estimation/test_ekf.cpp
    estimation/test_stereo_measurement.cpp)

  activesense_add_test_module(grip SLOW
    grip/test_exploration.cpp
    grip/test_kernel_q.cpp
    grip/test_monte_carlo.cpp
    grip/test_movement_cost.cpp
    grip/test_policy.cpp
    grip/test_sample_file.cpp
    grip/test_trial_learning.cpp)

  activesense_add_test_module(hw hw/test_devices.cpp hw/test_joint_head.cpp)

  activesense_add_test_module(vision
    vision/test_hierarchical_tracker.cpp
    vision/test_region_tracker.cpp
    vision/test_roi_pyramid.cpp
    vision/test_stereo_match.cpp)

  activesense_add_test_module(zoom SLOW
    zoom/test_bivariate_normal.cpp
    zoom/test_criterion.cpp
    zoom/test_planner.cpp
    zoom/test_visibility.cpp)

  if(TARGET activesense_sim)
    activesense_add_test_module(sim SLOW sim/test_calibration_error.cpp sim/test_devices.cpp sim/test_lighting.cpp sim/test_operator.cpp sim/test_rating_oracle.cpp sim/test_timing.cpp
                                sim/test_robot_body.cpp sim/test_object_catalogue.cpp sim/test_turntable_training.cpp sim/test_world.cpp)
    target_link_libraries(test_sim PRIVATE activesense_sim)
  endif()
  if(TARGET activesense_sim)
    activesense_add_test_module(task SLOW
      task/test_active_vision.cpp
      task/test_base_controllers.cpp
      task/test_ego_motion.cpp
      task/test_frame_period.cpp
      task/test_head_follow_monitor.cpp
      task/test_gaze_controller.cpp
      task/test_gripping_task.cpp
      task/test_pose_search.cpp
      task/test_stereo_target_tracker.cpp
      task/test_target_geometry.cpp
      task/test_task_failure.cpp
      task/test_training_session.cpp)
    target_link_libraries(test_task PRIVATE activesense_sim_fixture)  # adapters/sim/CMakeLists.txt
  endif()
  if(TARGET activesense_sim AND TARGET activesense_replay AND TARGET activesense_head)
    # The fault matrix runs the task on the simulated robot, and on a serial head over
    # pseudo-terminals (tests/support's fake PTU and servo bus).
    activesense_add_test_module(replay replay/test_fault_matrix.cpp replay/test_replay.cpp)
    target_link_libraries(test_replay PRIVATE activesense_sim_fixture activesense_replay activesense_head)
    target_compile_definitions(test_replay PRIVATE ACTIVESENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()

  if(TARGET activesense_v4l2)
    activesense_add_test_module(v4l2 v4l2/test_v4l2.cpp)
    target_link_libraries(test_v4l2 PRIVATE activesense_v4l2)
  endif()

  # Tests on the real data beside the project, registered only when it is found.
  if(ACTIVESENSE_DATA_DIR AND EXISTS "${ACTIVESENSE_DATA_DIR}/opencv-stereo")
    find_package(OpenCV 4 REQUIRED COMPONENTS calib3d)
    set(_geometry_data_sources geometry/data_opencv_stereo.cpp)
    if(EXISTS "${ACTIVESENSE_DATA_DIR}/rtabmap-stereo/stereo_rect")
      list(APPEND _geometry_data_sources geometry/data_camera_info.cpp)
    endif()
    activesense_add_test_module(geometry_data ${_geometry_data_sources})
    target_link_libraries(test_geometry_data PRIVATE opencv_calib3d)
    activesense_add_test_module(vision_data vision/data_real_sequences.cpp)
    activesense_add_test_module(classify_data classify/data_coil.cpp)
    if(TARGET activesense_v4l2)
      activesense_add_test_module(v4l2_data v4l2/data_v4l2.cpp)
      target_link_libraries(test_v4l2_data PRIVATE activesense_v4l2)
    endif()
  else()
    message(STATUS "ActiveSense: no real data at '${ACTIVESENSE_DATA_DIR}'; data-driven tests are not registered")
  endif()
endif()

# Compile-time checks: scripts/test compiles them in its clang (sanitizer) build, whose front end
# takes a third of g++'s time on the task's headers, and leaves them out of its Release build.
option(ACTIVESENSE_HEADER_TESTS "Compile every public header alone, and the umbrella header in two units" ON)
if(ACTIVESENSE_HEADER_TESTS)
  # Every public header compiles alone, from a translation unit of its own; but the umbrellas
  # (activesense.hpp, activesense/<module>.hpp), which only include headers checked here and
  # compile in the umbrella check below (their checks cost 2 CPU-minutes).
  file(GLOB_RECURSE _activesense_headers RELATIVE "${PROJECT_SOURCE_DIR}/include"
       CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/activesense/*.hpp")
  set(_self_contained_sources "")
  foreach(header IN LISTS _activesense_headers)
    string(REGEX REPLACE "\\.hpp$" "" stem_path "${header}")
    if(header STREQUAL "activesense/activesense.hpp" OR IS_DIRECTORY "${PROJECT_SOURCE_DIR}/include/${stem_path}")
      continue()
    endif()
    string(MAKE_C_IDENTIFIER "${header}" stem)
    set(source "${CMAKE_CURRENT_BINARY_DIR}/self_contained/${stem}.cpp")
    file(CONFIGURE OUTPUT "${source}" CONTENT "#include \"${header}\"\n#include \"${header}\"  // include guard\n")
    list(APPEND _self_contained_sources "${source}")
  endforeach()
  add_executable(test_headers_self_contained headers/self_contained_main.cpp ${_self_contained_sources})
  target_link_libraries(test_headers_self_contained PRIVATE activesense activesense_project_options)
  add_test(NAME "headers: each public header is self-contained" COMMAND test_headers_self_contained)

  # Every member of the templates compiles for both scalars, also those no test calls: explicit
  # instantiations, each file after its header alone. A compile check like the header checks: in
  # a program of its own, compiled like them (below), not in the unit tests.
  file(GLOB _activesense_instantiations CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/instantiations/*.cpp")
  add_executable(test_instantiations headers/self_contained_main.cpp ${_activesense_instantiations})
  target_link_libraries(test_instantiations PRIVATE activesense activesense_project_options)
  add_test(NAME "headers: every member of the templates compiles for both scalars" COMMAND test_instantiations)

  # The umbrella header in two translation units linked together: no ODR violations.
  add_executable(test_headers_odr headers/odr_a.cpp headers/odr_b.cpp)
  target_link_libraries(test_headers_odr PRIVATE activesense activesense_project_options)
  add_test(NAME "headers: umbrella header links from two translation units" COMMAND test_headers_odr)
  # These checks are about compiling and linking: their units are compiled without optimisation,
  # debug information or sanitizer instrumentation (in the sanitizer build that halves their cost).
  foreach(check IN ITEMS test_headers_self_contained test_instantiations test_headers_odr)
    target_compile_options(${check} PRIVATE -O0 -g0)
    set_target_properties(${check} PROPERTIES ACTIVESENSE_UNINSTRUMENTED ON)
  endforeach()
endif()

add_subdirectory(consumer)
if(TARGET activesense_python)
  add_subdirectory(python)
endif()

add_test(NAME "version: package.xml agrees with version.hpp"
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_version.cmake)
if(ACTIVESENSE_UNIT_TESTS AND TARGET activesense_head)
  # The serial protocols, scripted byte for byte, and end to end over pseudo-terminals; the head
  # configuration and the bring-up sweep.
  activesense_add_test_module(devices ptu/test_ptu_protocol.cpp dynamixel/test_dynamixel.cpp
                              serial/test_serial_end_to_end.cpp head/test_head_config.cpp)
  target_link_libraries(test_devices PRIVATE activesense_head)
  target_compile_definitions(test_devices PRIVATE ACTIVESENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET activesense_ros)
  # The ROS adapters: conversions, bags, the head's URDF (read by liburdf) and the markers
  # without a master; the topic devices and the whole sim.launch graph on a rosmaster the tests
  # start on a free loopback port.
  # The URDF's test needs ROS's parser (liburdf-dev, scripts/setup installs it).
  find_package(urdf QUIET CONFIG)
  set(_ros_test_sources ros/test_conversions.cpp ros/test_bag.cpp ros/test_markers.cpp ros/test_topic_devices.cpp
      ros/test_launch.cpp)
  if(urdf_FOUND)
    list(APPEND _ros_test_sources ros/test_head_description.cpp)
  else()
    message(STATUS "ActiveSense: liburdf not found, the head URDF's parser test not built")
  endif()
  # The camera_info round trip with ROS's own reader and writer (libcamera-calibration-parsers-dev).
  find_package(camera_calibration_parsers QUIET CONFIG)
  if(camera_calibration_parsers_FOUND)
    list(APPEND _ros_test_sources ros/test_camera_info_parsers.cpp)
  else()
    message(STATUS "ActiveSense: camera_calibration_parsers not found, the camera_info round trip with ROS not built")
  endif()
  activesense_add_test_module(ros ${_ros_test_sources})
  target_link_libraries(test_ros PRIVATE activesense_ros activesense_sim ${urdf_LIBRARIES}
                                         ${camera_calibration_parsers_LIBRARIES})
  target_include_directories(test_ros SYSTEM PRIVATE ${urdf_INCLUDE_DIRS} ${camera_calibration_parsers_INCLUDE_DIRS})
  target_compile_definitions(test_ros PRIVATE ACTIVESENSE_ROS_PACKAGE_DIR="${ACTIVESENSE_ROS_PACKAGE_DIR}")
  add_dependencies(test_ros activesense_node activesense_sim_bridge activesense_head_description)
  # The URDF program as the launch files run it: check_urdf (liburdfdom-tools) accepts its output
  # from config/robot.yaml; roslaunch resolves both launch files (the URDF by rosrun, the
  # parameter file loaded); --version, a usage error and a malformed file exit 0, 2 and 1.
  find_program(ACTIVESENSE_CHECK_URDF check_urdf)
  find_program(ACTIVESENSE_ROSLAUNCH roslaunch)
  find_package(Python3 COMPONENTS Interpreter)
  if(ACTIVESENSE_CHECK_URDF AND ACTIVESENSE_ROSLAUNCH AND Python3_Interpreter_FOUND)
    add_test(NAME "ros: the head's URDF passes check_urdf, the launch files resolve, exit statuses"
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:activesense_head_description>
                     -DCHECK_URDF=${ACTIVESENSE_CHECK_URDF} -DROSLAUNCH=${ACTIVESENSE_ROSLAUNCH}
                     -DPACKAGE_DIR=${ACTIVESENSE_ROS_PACKAGE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/head_urdf
                     -DPYTHON=${Python3_EXECUTABLE}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/ros/check_head_description.cmake)
  else()
    message(STATUS "ActiveSense: check_urdf (liburdfdom-tools), roslaunch or python3 not found, the URDF program's test not registered")
  endif()
  if(ACTIVESENSE_DATA_DIR AND EXISTS "${ACTIVESENSE_DATA_DIR}/rosbag-fiducials")
    activesense_add_test_module(ros_data ros/data_bags.cpp)
    target_link_libraries(test_ros_data PRIVATE activesense_ros)
  endif()
endif()

if(ACTIVESENSE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
