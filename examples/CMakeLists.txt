# Programs a user runs. activesense_add_example(<name> <sources...>)
find_package(CLI11 2 REQUIRED)

function(activesense_add_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE activesense CLI11::CLI11 activesense_project_options)
endfunction()

activesense_add_example(stereo_tracking stereo_tracking.cpp)
activesense_add_example(grip_cost_bias grip_cost_bias.cpp)

if(TARGET activesense_v4l2)
  activesense_add_example(track_sequence track_sequence.cpp)
  target_link_libraries(track_sequence PRIVATE activesense_v4l2)
  activesense_add_example(calibrate_zoom calibrate_zoom.cpp)
  target_link_libraries(calibrate_zoom PRIVATE activesense_v4l2)
endif()

activesense_add_example(eval_pose eval_pose/main.cpp)

if(TARGET activesense_sim)
  foreach(program grip_demo train_grip grip_experiment)
    activesense_add_example(${program} ${program}.cpp)
    target_link_libraries(${program} PRIVATE activesense_sim)
  endforeach()
  find_package(Threads REQUIRED)
  target_link_libraries(grip_experiment PRIVATE Threads::Threads)
endif()

if(TARGET activesense_head)
  activesense_add_example(head_bringup head_bringup.cpp)
  target_link_libraries(head_bringup PRIVATE activesense_head)
endif()

# Smoke tests of the programs: they run, and end with success.
if(ACTIVESENSE_BUILD_TESTS AND TARGET train_grip)
  add_test(NAME "examples: train_grip runs two rated trials and writes the sample file"
           COMMAND train_grip --trials 2 --out "${CMAKE_CURRENT_BINARY_DIR}/smoke_grip_samples.txt")
  set_tests_properties("examples: train_grip runs two rated trials and writes the sample file" PROPERTIES TIMEOUT 300)
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET grip_experiment)
  set(name "examples: grip_experiment, 2 series x 2, writes sane JSON figures")
  add_test(NAME "${name}"
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:grip_experiment>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_grip_experiment
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_grip_experiment.cmake)
  set_tests_properties("${name}" PROPERTIES TIMEOUT 600)
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET calibrate_zoom AND ACTIVESENSE_DATA_DIR AND
   EXISTS "${ACTIVESENSE_DATA_DIR}/opencv-stereo")
  add_test(NAME "examples: calibrate_zoom calibrates one setting from the OpenCV chessboard samples"
           COMMAND calibrate_zoom --setting "0=${ACTIVESENSE_DATA_DIR}/opencv-stereo/left*.jpg" --board 9x6)
  set_tests_properties("examples: calibrate_zoom calibrates one setting from the OpenCV chessboard samples"
                       PROPERTIES PASS_REGULAR_EXPRESSION "13/13 +53[0-9]\\.")
endif()
if(ACTIVESENSE_BUILD_TESTS AND ACTIVESENSE_DATA_DIR AND EXISTS "${ACTIVESENSE_DATA_DIR}/coil20")
  add_test(NAME "examples: eval_pose on COIL-20 objects 1-4 writes its JSON"
           COMMAND eval_pose --data "${ACTIVESENSE_DATA_DIR}/coil20" --objects 1-4 --method both
                   --json "${CMAKE_CURRENT_BINARY_DIR}/smoke_eval_pose.json")
endif()
