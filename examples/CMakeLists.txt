# Programs a user runs. activesense_add_example(<name> <sources...>)
find_package(CLI11 2 REQUIRED)

function(activesense_add_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE activesense CLI11::CLI11 activesense_project_options)
endfunction()

activesense_add_example(stereo_tracking stereo_tracking.cpp)
activesense_add_example(grip_cost_bias grip_cost_bias.cpp)

find_package(OpenCV 4 REQUIRED COMPONENTS videoio)
activesense_add_example(track_sequence track_sequence.cpp)
target_link_libraries(track_sequence PRIVATE opencv_videoio)

activesense_add_example(eval_pose eval_pose/main.cpp)

if(TARGET activesense_sim)
  activesense_add_example(grip_demo grip_demo.cpp)
  target_link_libraries(grip_demo PRIVATE activesense_sim)
endif()
if(TARGET activesense_sim)
  activesense_add_example(train_grip train_grip.cpp)
  target_link_libraries(train_grip PRIVATE activesense_sim)
endif()

# Smoke tests of the programs: they run, and end with success.
if(ACTIVESENSE_BUILD_TESTS AND TARGET train_grip)
  add_test(NAME "examples: train_grip runs two rated trials and writes the sample file"
           COMMAND train_grip --trials 2 --out "${CMAKE_CURRENT_BINARY_DIR}/smoke_grip_samples.txt")
  set_tests_properties("examples: train_grip runs two rated trials and writes the sample file" PROPERTIES TIMEOUT 300)
endif()
if(ACTIVESENSE_BUILD_TESTS AND ACTIVESENSE_DATA_DIR AND EXISTS "${ACTIVESENSE_DATA_DIR}/coil20")
  add_test(NAME "examples: eval_pose on COIL-20 objects 1-4 writes its JSON"
           COMMAND eval_pose --data "${ACTIVESENSE_DATA_DIR}/coil20" --objects 1-4 --method both
                   --json "${CMAKE_CURRENT_BINARY_DIR}/smoke_eval_pose.json")
endif()
