<launch>
  <!-- The gripping task on a real robot: the robot's own drivers publish the cameras, the joint
       states and the odometry and take the commands (docs/ros.md lists the topics); this file
       starts activesense_node with a parameter file, the head's URDF from the same file and
       robot_state_publisher (TF of the head's links, the images' optical frames).
       roslaunch activesense robot.launch parameters:=/etc/activesense/robot.yaml   (docs/ros.md) -->
  <arg name="parameters" default="$(find activesense)/config/robot.yaml"
       doc="activesense_node's parameters (config/robot.yaml is the template)"/>
  <arg name="target_roi" default="target_roi" doc="the operator's selection (sensor_msgs/RegionOfInterest, left image)"/>
  <arg name="head_description" default="true"
       doc="publish the head's URDF and TF (false: the robot's own robot_description holds the head)"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/activesense.rviz"/>

  <group if="$(arg head_description)">
    <param name="robot_description"
           command="rosrun activesense activesense_head_description --parameters $(arg parameters)"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="activesense_state_publisher"/>
  </group>

  <node pkg="activesense" type="activesense_node" name="activesense_node" output="screen" required="true">
    <rosparam command="load" file="$(arg parameters)"/>
    <remap from="target_roi" to="$(arg target_roi)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find activesense)/rviz/activesense.rviz"/>
</launch>
