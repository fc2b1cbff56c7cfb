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
