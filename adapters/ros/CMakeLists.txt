# ROS 1 (component `ros`), built when Debian's ROS 1 development packages are found: the hw/
# devices on ROS topics, rosbag replay and recording, the head's URDF and the task's rviz
# markers, and three programs, activesense_node (the gripping task as a ROS node),
# activesense_sim_bridge (the simulated robot on the same topics) and
# activesense_head_description (the head's URDF for robot_description), with launch files for the
# simulated robot on one machine and for a real robot, and an rviz configuration (docs/ros.md).
#
option(ACTIVESENSE_BUILD_ROS "Build the ros component when ROS 1 is found" ON)
if(NOT ACTIVESENSE_BUILD_ROS)
  message(STATUS "ActiveSense: component ros not built (ACTIVESENSE_BUILD_ROS is OFF)")
  return()
endif()

include(ActiveSenseFindRos)
activesense_find_ros(_activesense_ros roscpp rosbag roslz4 cv_bridge message_filters tf2_ros std_msgs std_srvs
                     sensor_msgs geometry_msgs nav_msgs trajectory_msgs diagnostic_msgs visualization_msgs)
if(NOT _activesense_ros_FOUND)
  message(STATUS "ActiveSense: ROS 1 package ${_activesense_ros_MISSING} not found, component ros not built")
  return()
endif()
# The ROS packages give include folders and libraries (absolute paths and -l flags), which the
# component exports as they are: a consumer needs no ROS CMake (nor its Python) to link it.

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
# The bag reader decompresses bz2 and lz4 chunks to check their records before librosbag reads them.
find_package(BZip2 REQUIRED)
activesense_add_component(ros
  SOURCES src/conversions.cpp src/joint_topics.cpp src/topic_camera.cpp src/topic_head.cpp src/topic_lens.cpp
          src/topic_base.cpp src/topic_gripper.cpp src/bag_replay.cpp src/bag_recorder.cpp src/topic_robot.cpp
          src/task_publisher.cpp src/task_markers.cpp src/head_description.cpp src/node_parameters.cpp
  PUBLIC_LINK opencv_core opencv_imgproc opencv_imgcodecs ${_activesense_ros_LIBRARIES} ${BZIP2_LIBRARIES}
  DEPENDENCIES "OpenCV 4 COMPONENTS core imgproc imgcodecs")
# ROS's headers are system headers: their warnings are not ours.
target_include_directories(activesense_ros SYSTEM PUBLIC ${_activesense_ros_INCLUDE_DIRS})

# The ROS package in the build tree: package.xml, the launch files and the programs in one
# folder, found by roslaunch through ROS_PACKAGE_PATH=<build>/ros.
set(ACTIVESENSE_ROS_PACKAGE_DIR "${PROJECT_BINARY_DIR}/ros/activesense" CACHE INTERNAL "")
configure_file("${PROJECT_SOURCE_DIR}/package.xml" "${ACTIVESENSE_ROS_PACKAGE_DIR}/package.xml" COPYONLY)
set(_activesense_ros_share_files launch/sim.launch launch/robot.launch config/robot.yaml rviz/activesense.rviz)
foreach(file IN LISTS _activesense_ros_share_files)
  configure_file(${file} "${ACTIVESENSE_ROS_PACKAGE_DIR}/${file}" COPYONLY)
endforeach()

add_executable(activesense_node nodes/activesense_node.cpp)
target_link_libraries(activesense_node PRIVATE activesense_ros activesense_project_options)
add_executable(activesense_sim_bridge nodes/sim_bridge.cpp)
target_link_libraries(activesense_sim_bridge PRIVATE activesense_ros activesense_sim activesense_project_options)
find_package(CLI11 2 REQUIRED)
add_executable(activesense_head_description nodes/head_description.cpp)
target_link_libraries(activesense_head_description PRIVATE activesense_ros CLI11::CLI11 activesense_project_options)
set_target_properties(activesense_node activesense_sim_bridge activesense_head_description PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${ACTIVESENSE_ROS_PACKAGE_DIR}")

if(ACTIVESENSE_INSTALL)
  # catkin's install layout: share/<package> for package.xml and launch files, lib/<package>
  # for the programs, and the marker that makes the prefix a workspace roslaunch searches.
  install(FILES "${PROJECT_SOURCE_DIR}/package.xml" DESTINATION share/activesense)
  foreach(file IN LISTS _activesense_ros_share_files)
    get_filename_component(folder ${file} DIRECTORY)
    install(FILES ${file} DESTINATION share/activesense/${folder})
  endforeach()
  install(TARGETS activesense_node activesense_sim_bridge activesense_head_description
          RUNTIME DESTINATION lib/activesense)
  install(FILES marker.catkin DESTINATION . RENAME .catkin)
endif()
