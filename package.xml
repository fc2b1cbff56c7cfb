<?xml version="1.0"?>
<package format="3">
  <name>activesense</name>
  <version>0.1.0</version>
  <description>Active vision for mobile robots: hierarchical region tracking, stereo EKF, entropy-based
    zoom planning, grip-direction learning, pose classification.</description>
  <maintainer email="activesense@example.org">ActiveSense developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <test_depend>catch2</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
