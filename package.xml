<?xml version="1.0"?>
<package format="3">
  <name>activesense</name>
  <version>0.1.0</version>
  <description>Active vision for mobile robots: hierarchical region tracking, stereo EKF, entropy-based
    zoom planning, grip-direction learning, pose classification.</description>
  <maintainer email="activesense@example.org">ActiveSense developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <!-- The library -->
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>boost</depend>
  <depend>yaml-cpp</depend>
  <!-- The ros component (adapters/ros): the devices on topics, bags, the node and the sim bridge -->
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>roslz4</depend>  <!-- the bag reader checks lz4 and bz2 chunks before librosbag reads them -->
  <depend>bzip2</depend>
  <depend>cv_bridge</depend>
  <depend>message_filters</depend>
  <depend>tf2_ros</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>visualization_msgs</depend>
  <build_depend>cli11</build_depend>  <!-- the programs' command lines (examples/, activesense_head_description) -->
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbash</exec_depend>  <!-- rosrun: the launch files run activesense_head_description -->
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>urdf</test_depend>
  <test_depend>liburdfdom-tools</test_depend>  <!-- check_urdf -->
  <test_depend>camera_calibration_parsers</test_depend>  <!-- the camera_info round trip with ROS -->
  <!-- The Python package (adapters/python) -->
  <build_depend>pybind11-dev</build_depend>
  <depend>python3-dev</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>  <!-- examples/python: the figures -->
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>catch2</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>benchmark</test_depend>  <!-- bench/ (Google Benchmark); ViSP, the tracker's peer there, has no
                                             rosdep key for Debian's libvisp-dev ('visp' is ROS's build of it) -->
  <test_depend>clang</test_depend>  <!-- scripts/test's sanitizer build and tests/fuzz (libFuzzer) -->
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
