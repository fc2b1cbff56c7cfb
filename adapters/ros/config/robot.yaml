# activesense_node's parameters on a real robot (launch/robot.launch loads them into the node's
# private namespace; activesense_head_description reads the head's figures from the same file).
# Every parameter and its default: docs/ros.md. Edit the calibration files, the topics and the
# head's figures to your robot.

# Models: examples/grip_demo or examples/train_grip write them (or a training session, ~start_training).
classifier_file: /var/lib/activesense/classifier.yml
grip_samples_file: /var/lib/activesense/grip_samples.txt
training_trials: 30
autostart: ""            # "run", "training", or "" to wait for ~start_run / ~start_training

# Cameras (the drivers' topics) and the stereo pairing.
left_image: stereo/left/image_raw
left_camera_info: stereo/left/camera_info
right_image: stereo/right/image_raw
right_camera_info: stereo/right/camera_info
image_transport: raw     # or compressed (image_raw/compressed) over a slow link
stereo_slop_s: 0.005
queue_size: 1

# Lenses: zoom tables written by examples/calibrate_zoom (one per camera).
left_lens_calibration_file: /var/lib/activesense/left_lens.yml
right_lens_calibration_file: /var/lib/activesense/right_lens.yml
lens_speed_per_s: 400.0  # the zoom motors' top speed, lens position units per second

# The head (geometry::StereoHead; the URDF is built from these too).
head_baseline_m: 0.30
tilt_min_deg: -60.0
tilt_max_deg: 60.0
vergence_min_deg: -45.0
vergence_max_deg: 45.0
joint_states: joint_states
head_command_mode: trajectory     # or float64 (one std_msgs/Float64 topic per joint)
head_command_topic: head_controller/command
lens_command_mode: trajectory
lens_command_topic: zoom_controller/command
gripper_command_mode: trajectory
gripper_command_topic: gripper_controller/command

# The base (REP 105) and the task.
cmd_vel: cmd_vel
odom: odom
head_in_base_x_m: 0.10
head_in_base_y_m: 0.0
head_in_base_z_m: 0.80
max_speed_m_s: 0.25      # the base's top speed in the approach and the circle
device_timeout_s: 1.0
