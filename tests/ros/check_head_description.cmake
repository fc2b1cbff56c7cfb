# ctest "ros: the head's URDF passes check_urdf, ...": activesense_head_description as the launch
# files run it. -DPROGRAM, -DCHECK_URDF, -DROSLAUNCH, -DPACKAGE_DIR (the package in the build
# tree), -DWORK_DIR, -DPYTHON.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/check_helpers.cmake)

# From the real robot's parameter file: check_urdf (urdfdom's own parser) reads the whole tree.
run(0 "${PROGRAM}" --parameters "${PACKAGE_DIR}/config/robot.yaml" -o "${WORK_DIR}/head.urdf")
run(0 "${CHECK_URDF}" "${WORK_DIR}/head.urdf")
require_in("${out}" "robot name is: activesense_head")
require_in("${out}" "root Link: activesense_head has 1 child(ren)")
foreach(link activesense_tilt_link left_vergence_link left_camera_link left_camera_optical_frame
             right_vergence_link right_camera_link right_camera_optical_frame)
  require_in("${out}" "):  ${link}\n")
endforeach()

# The file's baseline, an option over it; the standard output.
file(WRITE "${WORK_DIR}/wide.yaml" "head_baseline_m: 0.5\ntilt_max_deg: 30\nother_parameter: ignored\n")
run(0 "${PROGRAM}" --parameters "${WORK_DIR}/wide.yaml")
require_in("${out}" "<origin xyz=\"0 0.25 0\"")
require_in("${out}" "upper=\"0.5235987755982988\"")
run(0 "${PROGRAM}" --parameters "${WORK_DIR}/wide.yaml" --baseline-m 0.2)
require_in("${out}" "<origin xyz=\"0 0.1 0\"")

# Exit statuses: 0 --version, 2 a usage error, 1 a file that cannot be used (named).
run(0 "${PROGRAM}" --version)
require_in("${out}" "ActiveSense ")
run(2 "${PROGRAM}" --baseline-m 20)  # beyond its range (10 m)
run(2 "${PROGRAM}" --no-such-option)
file(WRITE "${WORK_DIR}/broken.yaml" "head_baseline_m: [0.3\n")
run(1 "${PROGRAM}" --parameters "${WORK_DIR}/broken.yaml")
require_in("${err}" "broken.yaml")
file(WRITE "${WORK_DIR}/negative.yaml" "head_baseline_m: -0.3\n")
run(1 "${PROGRAM}" --parameters "${WORK_DIR}/negative.yaml")
require_in("${err}" "'head_baseline_m' must be a finite number in")
file(WRITE "${WORK_DIR}/inverted.yaml" "tilt_min_deg: 20\ntilt_max_deg: 10\n")
run(1 "${PROGRAM}" --parameters "${WORK_DIR}/inverted.yaml")
require_in("${err}" "tilt_min_rad")

# roslaunch resolves both launch files without a master: the URDF by rosrun, robot.launch's
# parameter file loaded into the node's namespace.
get_filename_component(package_path "${PACKAGE_DIR}" DIRECTORY)
set(env ${CMAKE_COMMAND} -E env "ROS_PACKAGE_PATH=${package_path}" "ROS_HOME=${WORK_DIR}/ros_home")
run(0 ${env} "${ROSLAUNCH}" --dump-params activesense robot.launch)
file(WRITE "${WORK_DIR}/robot_params.yaml" "${out}")
run(0 ${env} "${ROSLAUNCH}" --dump-params activesense sim.launch "models:=${WORK_DIR}")
file(WRITE "${WORK_DIR}/sim_params.yaml" "${out}")
run(0 "${PYTHON}" -c "
import sys, yaml
robot = yaml.safe_load(open(sys.argv[1]))
sim = yaml.safe_load(open(sys.argv[2]))
for params in (robot, sim):
    assert '<robot name=\"activesense_head\">' in params['/robot_description'], params.keys()
assert robot['/activesense_node/head_baseline_m'] == 0.3
assert robot['/activesense_node/left_lens_calibration_file'].endswith('left_lens.yml')
assert sim['/activesense_node/lens_wide_focal_px'] == 500.0
" "${WORK_DIR}/robot_params.yaml" "${WORK_DIR}/sim_params.yaml")

# The rviz configuration is YAML (rviz's own format) and shows the topics the node publishes.
run(0 "${PYTHON}" -c "
import sys, yaml
config = yaml.safe_load(open(sys.argv[1]))
displays = {d['Class']: d for d in config['Visualization Manager']['Displays']}
assert displays['rviz/MarkerArray']['Marker Topic'] == '/activesense_node/markers'
assert displays['rviz/Image']['Image Topic'] == '/activesense_node/debug_image'
assert displays['rviz/RobotModel']['Robot Description'] == 'robot_description'
assert config['Visualization Manager']['Global Options']['Fixed Frame'] == 'odom'
" "${PACKAGE_DIR}/rviz/activesense.rviz")
