# Helpers of the ctest scripts that run programs (cmake -P): run(STATUS COMMAND...) runs a
# command and fails the test unless it exits with STATUS, leaving its output in `out` and `err`;
# require_in(TEXT WHAT) fails the test unless TEXT holds WHAT.
function(run expected_status)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status STREQUAL "${expected_status}")
    message(FATAL_ERROR "${ARGN}: exit status ${status}, expected ${expected_status}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

function(require_in text what)
  string(FIND "${text}" "${what}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "'${what}' not found in:\n${text}")
  endif()
endfunction()
