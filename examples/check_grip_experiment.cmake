# Runs grip_experiment with a small count and checks its JSON: every key of the issue's form is
# there, counts are [count, out of] with count <= out of, and the numbers are sane (finite where
# they must be, within physical ranges) - not that they equal the paper's. The models come from
# TRAIN_GRIP (train_grip) run first with the same settings into a --models folder: the experiment
# must load them, not train its own. Then the same study in two shards and their merge: the same
# experiments.csv, and the same JSON but for the wall-clock figures.
file(REMOVE_RECURSE ${OUT}/models)
execute_process(COMMAND ${TRAIN_GRIP} --seed 3 --trials 6 --object-yaw-deg 0 --models ${OUT}/models
                        --out ${OUT}/grip_samples.txt
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "train_grip exited with ${result}:\n${output}")
endif()
execute_process(COMMAND ${PROGRAM} --series 2 --per-series 2 --trials 6 --threads 2 --seed 3 --objects bottle
                        --models ${OUT}/models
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

# The arms and the claims: counts within the runs, intervals around their values.
foreach(arm 0 1)
  string(JSON runs GET "${json}" arms ${arm} runs)
  string(JSON early GET "${json}" arms ${arm} early_loss count)
  string(JSON late GET "${json}" arms ${arm} late_loss count)
  if(early GREATER runs OR late GREATER runs)
    message(FATAL_ERROR "arm ${arm}: early ${early}, late ${late} losses of ${runs} runs")
  endif()
  string(JSON error_runs GET "${json}" arms ${arm} error_m runs)
  if(error_runs GREATER 0)
    check_range("arms.${arm}.error_m.median" 0 1 arms ${arm} error_m median)
    set(median ${last_value})
    check_range("arms.${arm}.error_m.ci95[0]" 0 ${median} arms ${arm} error_m ci95 0)
    check_range("arms.${arm}.error_m.ci95[1]" ${median} 1 arms ${arm} error_m ci95 1)
  endif()
endforeach()
foreach(claim zoom_3d_error_reduction early_loss_reduction)
  string(JSON verdict GET "${json}" claims ${claim} verdict)
  if(NOT verdict MATCHES "^(confirmed|refuted|not decidable)$")
    message(FATAL_ERROR "claims.${claim}.verdict = '${verdict}'")
  endif()
endforeach()
message(STATUS "grip_experiment: ${experiments} experiments, JSON figures sane")

# Two shards and their merge against the unsharded run, submitted by scripts/slurm_experiment to
# a stand-in for sbatch that runs each job at once (SLURM_SCRIPT, FAKE_SBATCH); the shards load
# the models trained above.
file(REMOVE_RECURSE ${OUT}/slurm)
file(COPY ${OUT}/models DESTINATION ${OUT}/slurm)
execute_process(COMMAND ${CMAKE_COMMAND} -E env PROGRAM=${PROGRAM} SBATCH=${FAKE_SBATCH}
                        ${SLURM_SCRIPT} 2 ${OUT}/slurm --series 2 --per-series 2 --trials 6 --threads 1 --seed 3
                        --objects bottle
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 0 OR NOT output MATCHES "merge: job")
  file(GLOB logs ${OUT}/slurm/*.log)
  set(text "")
  foreach(log ${logs})
    file(READ ${log} content)
    string(APPEND text "--- ${log}:\n${content}\n")
  endforeach()
  message(FATAL_ERROR "scripts/slurm_experiment exited with ${result}:\n${output}\n${text}")
endif()
file(READ ${OUT}/slurm/shard_1.log log)
if(NOT log MATCHES "models: loaded")
  message(FATAL_ERROR "shard 1 did not load the models:\n${log}")
endif()
set(merged_dir ${OUT}/slurm/merged)
set(merged_json ${OUT}/slurm/figures.json)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/experiments.csv ${merged_dir}/experiments.csv
                RESULT_VARIABLE different)
if(different)
  message(FATAL_ERROR "the merged experiments.csv differs from the unsharded run's")
endif()
file(READ ${merged_json} merged)
foreach(key wall_s training_s threads)
  string(JSON json REMOVE "${json}" ${key})
  string(JSON merged REMOVE "${merged}" ${key})
endforeach()
if(NOT json STREQUAL merged)
  message(FATAL_ERROR "the merged JSON differs from the unsharded run's:\n${merged}\n--- unsharded:\n${json}")
endif()
# A shard missing, or one given twice, is refused.
execute_process(COMMAND ${PROGRAM} --merge ${OUT}/slurm/shard_1 --json ${OUT}/bad.json
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 1 OR NOT output MATCHES "shard 2 of 2 is missing")
  message(FATAL_ERROR "--merge of one shard of two: exit ${result}:\n${output}")
endif()
execute_process(COMMAND ${PROGRAM} --merge ${OUT}/slurm/shard_1 ${OUT}/slurm/shard_1 --json ${OUT}/bad.json
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 1 OR NOT output MATCHES "given twice")
  message(FATAL_ERROR "--merge of a shard twice: exit ${result}:\n${output}")
endif()
message(STATUS "grip_experiment: two shards (scripts/slurm_experiment) merged into the unsharded run's figures and experiments.csv")
