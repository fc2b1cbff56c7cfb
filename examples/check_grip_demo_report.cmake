# ctest "examples: grip_demo's report ...": a small grip_demo run (4 training trials) writes its
# report, summary.json is JSON with the run's figures and agrees with frames.csv, plot_figures.py
# draws the run from frames.csv as PNG and PDF, and models cached with other training settings
# are trained again (said so), not used. The run is recorded (--record): replay_info reads the
# run folder and PyYAML its metadata.yml and the models' training.yml; a second recorded run,
# killed (SIGKILL) in the middle, is readable to its last whole record. -DPROGRAM, -DREPLAY_INFO,
# -DPYTHON, -DPLOT, -DWORK.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run_demo report trials)
  execute_process(COMMAND "${PROGRAM}" --trials ${trials} --seed 3 --models "${WORK}/models" --out "${WORK}/${report}"
                          ${ARGN}
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  # 0: gripped; 1: the run failed (with 4 trials the planner may send it the wrong way): both leave a report.
  if(NOT status STREQUAL "0" AND NOT status STREQUAL "1")
    message(FATAL_ERROR "grip_demo --trials ${trials}: exit status ${status}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run_demo(report 4 --record "${WORK}/run")
execute_process(COMMAND "${PYTHON}" -c "
import csv, json, sys
report = sys.argv[1]
summary = json.load(open(report + '/summary.json'))
for key in ('success', 'failure', 'frames', 'simulated_s', 'wall_s', 'phases', 'classified_pose_deg', 'object', 'scene'):
    assert key in summary, key
assert isinstance(summary['success'], bool)
assert (summary['failure'] is None) == summary['success'], summary['failure']
rows = list(csv.DictReader(open(report + '/frames.csv')))
assert summary['frames'] == len(rows), (summary['frames'], len(rows))
assert summary['phases'] and summary['phases'][0]['phase'] == 'select_target', summary['phases'][:2]
assert summary['object'] == 'bottle'
" "${WORK}/report" RESULT_VARIABLE status OUTPUT_VARIABLE py_out ERROR_VARIABLE py_err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "summary.json does not hold the run's figures:\n${py_out}\n${py_err}")
endif()

# plot_figures.py KIND FILES... draws NAME.png and NAME.pdf in the report, the PNG not empty.
function(plot kind name)
  execute_process(COMMAND "${PYTHON}" "${PLOT}" ${kind} ${ARGN} --out "${WORK}/report/${name}.png"
                  RESULT_VARIABLE status OUTPUT_VARIABLE py_out ERROR_VARIABLE py_err)
  if(NOT status EQUAL 0 OR NOT EXISTS "${WORK}/report/${name}.png" OR NOT EXISTS "${WORK}/report/${name}.pdf")
    message(FATAL_ERROR "plot_figures.py ${kind}: status ${status}\n${py_out}\n${py_err}")
  endif()
  file(SIZE "${WORK}/report/${name}.png" png_size)
  if(png_size LESS 20000)
    message(FATAL_ERROR "${name}.png is ${png_size} bytes: an empty figure?")
  endif()
endfunction()
plot(run run "${WORK}/report/frames.csv")
plot(top top_view "${WORK}/report/summary.json" "${WORK}/report/frames.csv")

# The recorded run: replay_info reads it whole (every frame decoded), with both cameras' frames,
# the head's and lenses' states and the base's odometry; PyYAML reads metadata.yml as our reader
# does and training.yml with the settings the models were trained with.
function(replay_info folder rows)
  execute_process(COMMAND "${REPLAY_INFO}" "${folder}" --verify-frames RESULT_VARIABLE status OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "replay_info ${folder}: exit status ${status}\n${out}\n${err}")
  endif()
  foreach(row IN LISTS rows)
    if(NOT out MATCHES "\n  ${row} +[1-9]")
      message(FATAL_ERROR "replay_info ${folder}: no '${row}' records:\n${out}")
    endif()
  endforeach()
  set(out "${out}" PARENT_SCOPE)
endfunction()
replay_info("${WORK}/run" "camera_left +frame;camera_right +frame;lens_left +state;lens_right +command;head +state;head +command;base +odometry;base +velocity;gripper +state;gripper +close")
if(out MATCHES "incomplete")
  message(FATAL_ERROR "the run that ended by itself has an incomplete record:\n${out}")
endif()
execute_process(COMMAND "${PYTHON}" -c "
import sys, yaml
run, models = sys.argv[1], sys.argv[2]
metadata = yaml.safe_load(open(run + '/metadata.yml'))
assert metadata['format'] == 'activesense-run', metadata.get('format')
assert sorted(lens['device'] for lens in metadata['lenses']) == ['lens_left', 'lens_right'], metadata['lenses']
assert [head['device'] for head in metadata['heads']] == ['head'], metadata['heads']
assert 0.1 < metadata['heads'][0]['baseline_m'] < 1.0, metadata['heads'][0]
assert metadata['configuration']['program'] == 'grip_demo', metadata['configuration']
training = yaml.safe_load(open(models + '/training.yml'))
assert str(training['trials']) == '4', training
" "${WORK}/run" "${WORK}/models" RESULT_VARIABLE status OUTPUT_VARIABLE py_out ERROR_VARIABLE py_err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "PyYAML does not read the run's metadata.yml or the models' training.yml as written:\n${py_out}\n${py_err}")
endif()

# A recording killed in the middle of the run (the models cached: the run starts at once): the
# folder is readable to its last whole record, and its metadata.yml whole.
execute_process(COMMAND sh -c "
\"$1\" --trials 4 --seed 3 --models \"$2/models\" --out \"$2/killed_report\" --record \"$2/killed\" >/dev/null 2>&1 &
pid=$!
i=0
while [ $i -lt 600 ] && [ $(cat \"$2/killed/run.log\" 2>/dev/null | wc -l) -lt 400 ]; do sleep 0.1; i=$((i + 1)); done
kill -9 $pid
wait $pid
echo \"killed after $(wc -l < \"$2/killed/run.log\") lines\"" sh "${PROGRAM}" "${WORK}"
                RESULT_VARIABLE status OUTPUT_VARIABLE kill_out ERROR_VARIABLE kill_err)
message(STATUS "${kill_out}${kill_err}")
replay_info("${WORK}/killed" "camera_left +frame;camera_right +frame;head +state")

# The models were trained with 4 trials: asked for 5, grip_demo trains again and says why.
run_demo(retrained 5)
string(FIND "${out}" "were trained with other settings (trials 4, not 5" at)
if(at EQUAL -1)
  message(FATAL_ERROR "grip_demo --trials 5 did not say that the cached models have other settings:\n${out}")
endif()
