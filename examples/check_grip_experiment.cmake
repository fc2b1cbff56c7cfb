# Runs grip_experiment with a small count and checks its JSON: every key of the issue's form is
# there, counts are [count, out of] with count <= out of, and the numbers are sane (finite where
# they must be, within physical ranges) - not that they equal the paper's. The models come from
# TRAIN_GRIP (train_grip) run first with the same settings into a --models folder: the experiment
# must load them, not train its own.
file(REMOVE_RECURSE ${OUT}/models)
execute_process(COMMAND ${TRAIN_GRIP} --seed 3 --trials 6 --object-yaw-deg 0 --models ${OUT}/models
                        --out ${OUT}/grip_samples.txt
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "train_grip exited with ${result}:\n${output}")
endif()
execute_process(COMMAND ${PROGRAM} --series 2 --per-series 2 --trials 6 --threads 2 --seed 3 --models ${OUT}/models
                        --json ${OUT}/figures.json --out ${OUT}
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "grip_experiment exited with ${result}:\n${output}")
endif()
if(NOT output MATCHES "models: loaded [^\n]*classifier.yml and [^\n]*grip_samples.txt \\(6 rated trials\\)")
  message(FATAL_ERROR "grip_experiment did not load train_grip's models:\n${output}")
endif()
file(READ ${OUT}/figures.json json)

string(JSON experiments GET "${json}" experiments)
if(experiments LESS 4)
  message(FATAL_ERROR "experiments = ${experiments}, expected at least 2 x 2")
endif()

function(check_count label)
  string(JSON count GET "${json}" ${ARGN} 0)
  string(JSON of GET "${json}" ${ARGN} 1)
  if(count LESS 0 OR count GREATER of OR of GREATER experiments)
    message(FATAL_ERROR "${label}: [${count}, ${of}] is not a count out of at most ${experiments}")
  endif()
endfunction()
check_count("early_loss.fixed_zoom" early_loss fixed_zoom)
check_count("early_loss.zoom_planning" early_loss zoom_planning)
check_count("late_loss" late_loss)
check_count("grip_within_limits" grip_within_limits)
check_count("gripped" gripped)
string(JSON fixed GET "${json}" early_loss fixed_zoom 1)
string(JSON planned GET "${json}" early_loss zoom_planning 1)
math(EXPR total "${fixed} + ${planned}")
if(NOT total EQUAL experiments)
  message(FATAL_ERROR "fixed + zoom planning experiments = ${total}, not ${experiments}")
endif()

# Every run of the smoke count reaches classification in this seed's worlds, so the angle
# figures are finite, in degrees, and the percentiles ordered.
function(check_range label low high)
  string(JSON value GET "${json}" ${ARGN})
  if(value STREQUAL "" OR value MATCHES "nan|inf" OR value LESS low OR value GREATER high)
    message(FATAL_ERROR "${label} = ${value}, expected in [${low}, ${high}]")
  endif()
  set(last_value ${value} PARENT_SCOPE)
endfunction()
check_range("pose_error_deg.p50" 0 180 pose_error_deg p50)
check_range("pose_error_deg.p90" 0 180 pose_error_deg p90)
check_range("planning_error_deg.mean" -180 180 planning_error_deg mean)
check_range("planning_error_deg.sd" 0 180 planning_error_deg sd)
check_range("grip_angle_error_deg.p50" 0 180 grip_angle_error_deg p50)
check_range("grip_angle_error_deg.p75" 0 180 grip_angle_error_deg p75)
set(p75 ${last_value})
check_range("grip_angle_error_deg.p90" ${p75} 180 grip_angle_error_deg p90)
check_range("grip_position_mm.mean" -200 500 grip_position_mm mean)
check_range("position_rms_m.fixed_zoom" 0 1 position_rms_m fixed_zoom)
check_range("position_rms_m.zoom_planning" 0 1 position_rms_m zoom_planning)
check_range("wall_s" 0 600 wall_s)
foreach(file experiments.csv figure8.png)
  if(NOT EXISTS ${OUT}/${file})
    message(FATAL_ERROR "${OUT}/${file} was not written")
  endif()
endforeach()
message(STATUS "grip_experiment: ${experiments} experiments, JSON figures sane")
