<launch>
  <!-- The whole ROS graph on one machine, without hardware: the simulated robot on the robot's
       topics (activesense_sim_bridge) and the gripping task (activesense_node). The models are
       the ones examples/grip_demo trains and keeps (scripts/demo: build/grip_demo_models).
       roslaunch activesense sim.launch models:=$PWD/build/grip_demo_models   (docs/ros.md) -->
  <arg name="models" doc="folder with classifier.yml and grip_samples.txt (grip_demo --models)"/>
  <arg name="autostart" default="run" doc="'run', 'training', or '' to wait for ~start_run or ~start_training"/>
  <arg name="seed" default="1" doc="the simulated world's seed"/>
  <arg name="rate_hz" default="25" doc="simulated frames per wall-clock second at most (0: as fast as it renders)"/>
  <arg name="record_bag" default="" doc="a bag file to record the run to (empty: no recording)"/>
  <arg name="training_trials" default="30" doc="trials of a grip-training session (each rated on ~rate_trial)"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/activesense.rviz (Debian 12: apt-get install rviz)"/>

  <!-- The head's URDF (the simulated head's 0.30 m baseline, the node's default limits) and TF
       of its links from the joint states: the images' optical frames, the head on base_link. -->
  <param name="robot_description" command="rosrun activesense activesense_head_description --baseline-m 0.30"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find activesense)/rviz/activesense.rviz"/>

  <node pkg="activesense" type="activesense_sim_bridge" name="activesense_sim_bridge" output="screen" required="true">
    <param name="seed" value="$(arg seed)"/>
    <param name="rate_hz" value="$(arg rate_hz)"/>
  </node>

  <node pkg="activesense" type="activesense_node" name="activesense_node" output="screen" required="true">
    <!-- The operator's selection comes from the simulated operator. -->
    <remap from="target_roi" to="sim/target_roi"/>
    <param name="classifier_file" value="$(arg models)/classifier.yml"/>
    <param name="grip_samples_file" value="$(arg models)/grip_samples.txt"/>
    <param name="autostart" value="$(arg autostart)"/>
    <param name="record_bag" value="$(arg record_bag)"/>
    <param name="training_trials" value="$(arg training_trials)"/>
    <!-- The simulated robot's lenses (adapters/sim world.hpp: 500 px wide, 10x, 0..1000, 400 units/s). -->
    <param name="lens_wide_focal_px" value="500.0"/>
    <param name="lens_zoom_ratio" value="10.0"/>
    <param name="lens_max_position" value="1000.0"/>
    <param name="lens_sigma_px" value="0.5"/>
    <param name="lens_speed_per_s" value="400.0"/>
  </node>
</launch>
