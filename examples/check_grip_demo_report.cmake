# ctest "examples: grip_demo's report ...": a small grip_demo run (4 training trials) writes its
# report, summary.json is JSON with the run's figures and agrees with frames.csv, plot_figures.py
# draws the run from frames.csv as PNG and PDF, and models cached with other training settings
# are trained again (said so), not used. -DPROGRAM, -DPYTHON, -DPLOT, -DWORK.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run_demo report trials)
  execute_process(COMMAND "${PROGRAM}" --trials ${trials} --seed 3 --models "${WORK}/models" --out "${WORK}/${report}"
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  # 0: gripped; 1: the run failed (with 4 trials the planner may send it the wrong way): both leave a report.
  if(NOT status STREQUAL "0" AND NOT status STREQUAL "1")
    message(FATAL_ERROR "grip_demo --trials ${trials}: exit status ${status}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run_demo(report 4)
execute_process(COMMAND "${PYTHON}" -c "
import csv, json, sys
report = sys.argv[1]
summary = json.load(open(report + '/summary.json'))
for key in ('success', 'failure', 'frames', 'simulated_s', 'wall_s', 'phases', 'classified_pose_deg', 'object'):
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

execute_process(COMMAND "${PYTHON}" "${PLOT}" run "${WORK}/report/frames.csv" --out "${WORK}/report/run.png"
                RESULT_VARIABLE status OUTPUT_VARIABLE py_out ERROR_VARIABLE py_err)
if(NOT status EQUAL 0 OR NOT EXISTS "${WORK}/report/run.png" OR NOT EXISTS "${WORK}/report/run.pdf")
  message(FATAL_ERROR "plot_figures.py run: status ${status}\n${py_out}\n${py_err}")
endif()
file(SIZE "${WORK}/report/run.png" png_size)
if(png_size LESS 20000)
  message(FATAL_ERROR "run.png is ${png_size} bytes: an empty figure?")
endif()

# The models were trained with 4 trials: asked for 5, grip_demo trains again and says why.
run_demo(retrained 5)
string(FIND "${out}" "were trained with other settings (trials 4, not 5" at)
if(at EQUAL -1)
  message(FATAL_ERROR "grip_demo --trials 5 did not say that the cached models have other settings:\n${out}")
endif()
