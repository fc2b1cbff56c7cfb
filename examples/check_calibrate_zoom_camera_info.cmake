# ctest "examples: calibrate_zoom builds a lens table from camera_info files ...": two zoom
# settings given as ROS camera_info files (the format camera_calibration writes: plumb_bob D, no
# OpenCV directive) make a lens table that keeps their distortion, row for row, which PyYAML reads;
# --write-camera-info writes them back with the same numbers; a distortion the library does not
# model (rational_polynomial with k4) and a malformed POSITION=FILE exit 1 and 2, named.
# -DPROGRAM, -DPYTHON, -DWORK.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
include(${CMAKE_CURRENT_LIST_DIR}/../cmake/check_helpers.cmake)

function(camera_info file fx model d)
  file(WRITE "${file}" "image_width: 640
image_height: 480
camera_name: zoom
camera_matrix:
  rows: 3
  cols: 3
  data: [${fx}, 0, 321.5, 0, ${fx}, 238.25, 0, 0, 1]
distortion_model: ${model}
distortion_coefficients:
  rows: 1
  cols: 5
  data: [${d}]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [${fx}, 0, 321.5, 0, 0, ${fx}, 238.25, 0, 0, 0, 1, 0]
")
endfunction()

camera_info("${WORK}/wide.yaml" 512.5 plumb_bob "-0.25, 0.0625, 0.001, -0.0005, 0.0")
camera_info("${WORK}/long.yaml" 2050 plumb_bob "-0.05, 0.01, 0, 0, 0.0")
run(0 "${PROGRAM}" --camera-info "0=${WORK}/wide.yaml" --camera-info "400=${WORK}/long.yaml" --sigma-px 0.4
    --out "${WORK}/lens.yml" --write-camera-info "${WORK}/back_")
require_in("${out}" "lens table with 2 rows written")
run(0 "${PYTHON}" -c "
import sys, yaml
lens = yaml.safe_load(open(sys.argv[1]))
assert lens['format'] == 'activesense-lens', lens
table = lens['table_position_fx_fy_cx_cy_sigma']
assert table['rows'] == 2 and table['data'][0:6] == [0, 512.5, 512.5, 321.5, 238.25, 0.4], table
d = lens['distortion_k1_k2_p1_p2_k3']
assert d['rows'] == 2 and d['cols'] == 5, d
assert d['data'] == [-0.25, 0.0625, 0.001, -0.0005, 0.0, -0.05, 0.01, 0, 0, 0], d['data']
back = yaml.safe_load(open(sys.argv[2]))
assert back['distortion_model'] == 'plumb_bob'
assert back['distortion_coefficients']['data'] == [-0.05, 0.01, 0, 0, 0], back
assert back['camera_matrix']['data'][0] == 2050, back
" "${WORK}/lens.yml" "${WORK}/back_400.yaml")

camera_info("${WORK}/rational.yaml" 600 rational_polynomial "-0.1, 0.01, 0, 0, 0, 0.2, 0, 0")
file(READ "${WORK}/rational.yaml" text)
string(REPLACE "cols: 5" "cols: 8" text "${text}")
file(WRITE "${WORK}/rational.yaml" "${text}")
run(1 "${PROGRAM}" --camera-info "0=${WORK}/rational.yaml")
require_in("${err}" "rational.yaml")
require_in("${err}" "k4")
run(2 "${PROGRAM}" --camera-info "${WORK}/wide.yaml")
require_in("${err}" "POSITION=FILE")
run(2 "${PROGRAM}" --board 9x6)
