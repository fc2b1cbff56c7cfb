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
  <exec_depend>roslaunch</exec_depend>
  <!-- The Python package (adapters/python) -->
  <build_depend>pybind11-dev</build_depend>
  <depend>python3-dev</depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>catch2</test_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
