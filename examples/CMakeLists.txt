# Programs a user runs. activesense_add_example(<name> <sources...>). Each has --version and
# ends with 0 (success), 1 (the run failed) or 2 (a usage error): program.hpp.
find_package(CLI11 2 REQUIRED)

function(activesense_add_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE activesense CLI11::CLI11 activesense_project_options)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")  # program.hpp
endfunction()

activesense_add_example(stereo_tracking stereo_tracking.cpp)
# The README's C++ example and docs/bring-up.md's real-robot program; their tests check that the
# documents show these files as they are.
add_executable(quick_start quick_start.cpp)
target_link_libraries(quick_start PRIVATE activesense activesense_project_options)
if(TARGET activesense_v4l2 AND TARGET activesense_head AND TARGET activesense_dynamixel AND TARGET activesense_ros)
  add_executable(real_robot real_robot.cpp)
  target_link_libraries(real_robot PRIVATE activesense_v4l2 activesense_head activesense_dynamixel activesense_ros
                                           activesense_project_options)
endif()
activesense_add_example(grip_cost_bias grip_cost_bias.cpp)

if(TARGET activesense_v4l2)
  activesense_add_example(track_sequence track_sequence.cpp)
  target_link_libraries(track_sequence PRIVATE activesense_v4l2)
  activesense_add_example(calibrate_zoom calibrate_zoom.cpp)
  target_link_libraries(calibrate_zoom PRIVATE activesense_v4l2)
endif()

activesense_add_example(eval_pose eval_pose/main.cpp)

if(TARGET activesense_sim)
  find_package(Threads REQUIRED)  # grip_common.hpp trains several objects' sessions in parallel
  foreach(program grip_demo train_grip grip_experiment)
    activesense_add_example(${program} ${program}.cpp)
    target_link_libraries(${program} PRIVATE activesense_sim Threads::Threads)
  endforeach()
  target_link_libraries(grip_demo PRIVATE activesense_replay)  # --record
endif()

if(TARGET activesense_replay)
  activesense_add_example(replay_info replay_info.cpp)
  target_link_libraries(replay_info PRIVATE activesense_replay)
endif()

if(TARGET activesense_head)
  activesense_add_example(head_bringup head_bringup.cpp)
  target_link_libraries(head_bringup PRIVATE activesense_head)
endif()

# The bring-up tools a real robot needs, and the demo, go into the prefix's bin/ (the other
# simulated programs are run from the build tree).
if(ACTIVESENSE_INSTALL)
  foreach(tool calibrate_zoom head_bringup track_sequence replay_info grip_demo)
    if(TARGET ${tool})
      install(TARGETS ${tool} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
    endif()
  endforeach()
endif()

# The programs' exit statuses (program.hpp): --version, a usage error, a corrupt model file.
function(activesense_add_exit_status_test name program status)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "MATCH;SETUP" "ARGS")
  add_test(NAME "examples: ${name}"
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> "-DARGS=${arg_ARGS}" -DSTATUS=${status}
                   "-DMATCH=${arg_MATCH}" "-DSETUP=${arg_SETUP}"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/exit_status/${program}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_status.cmake)
endfunction()
# Every program: --version ends with 0, an unknown option with 2.
if(ACTIVESENSE_BUILD_TESTS)
  foreach(program stereo_tracking grip_cost_bias track_sequence calibrate_zoom eval_pose grip_demo train_grip
                  grip_experiment head_bringup replay_info)
    if(TARGET ${program})
      activesense_add_exit_status_test("${program} --version prints the version and ends with 0" ${program} 0
                                       ARGS --version MATCH "^ActiveSense [0-9]+\\.[0-9]+\\.[0-9]+")
      activesense_add_exit_status_test("${program} with an unknown option ends with 2" ${program} 2
                                       ARGS --no-such-option)
    endif()
  endforeach()
endif()
# The bring-up tools: a file that cannot be used ends with 1 and is named.
if(ACTIVESENSE_BUILD_TESTS AND TARGET head_bringup)
  activesense_add_exit_status_test("head_bringup with a malformed configuration says which and ends with 1"
                                   head_bringup 1 ARGS bad_head.yml SETUP "bad_head.yml=ptu: [\n"
                                   MATCH "bad_head.yml:2: malformed")
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    set(name "examples: the example head configuration is plain YAML: PyYAML reads it and head_bringup reads PyYAML's copy")
    add_test(NAME "${name}"
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:head_bringup> -DPYTHON=${Python3_EXECUTABLE}
                     -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/config/head.yml
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/smoke_head_config
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_head_config_yaml.cmake)
  endif()
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET track_sequence)
  activesense_add_exit_status_test("track_sequence with an input that is no sequence says so and ends with 1"
                                   track_sequence 1 ARGS --init 1,2,8,8 no_such_folder MATCH "no_such_folder: neither")
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET calibrate_zoom)
  activesense_add_exit_status_test("calibrate_zoom with a setting without views says which and ends with 1"
                                   calibrate_zoom 1 ARGS --setting 100=no_such_views MATCH "setting 100 \\(0 views")
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET eval_pose)
  activesense_add_exit_status_test("eval_pose with a folder without views says so and ends with 1" eval_pose 1
                                   ARGS --data . MATCH "no obj<O>__<deg>.png files")
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET grip_demo)
  activesense_add_exit_status_test("grip_demo with --trials out of range ends with 2" grip_demo 2 ARGS --trials 1)
  activesense_add_exit_status_test("grip_demo with an unknown --object ends with 2 and names the known ones" grip_demo 2
                                   ARGS --object cup MATCH "bottle")
  activesense_add_exit_status_test("grip_demo with a corrupt --models file says which and ends with 1" grip_demo 1
                                   ARGS --models corrupt_models SETUP "corrupt_models/training.yml=world_seed: [\n"
                                   MATCH "training.yml")
  activesense_add_exit_status_test("grip_demo with --ideal time and --processing-s ends with 2" grip_demo 2
                                   ARGS --ideal time --processing-s 0.16 MATCH "cannot be given with --ideal time")
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET train_grip)
  activesense_add_exit_status_test("train_grip with a missing --classifier file ends with 1" train_grip 1
                                   ARGS --classifier no_such_classifier.yml MATCH "no_such_classifier.yml")
  activesense_add_exit_status_test("train_grip with a corrupt --classifier file says which and ends with 1" train_grip 1
                                   ARGS --classifier bad_classifier.yml SETUP "bad_classifier.yml=format: 7\n"
                                   MATCH "bad_classifier.yml:0: 'format' must be a string")
  activesense_add_exit_status_test("train_grip with --ideal time and --processing-s ends with 2" train_grip 2
                                   ARGS --processing-s 0.1 --ideal head,time MATCH "cannot be given with --ideal time")
  activesense_add_exit_status_test("train_grip with an unknown --without part ends with 2" train_grip 2
                                   ARGS --without nothing)
  # A session whose target is lost in trial 8 (seed 2, 0.16 s processing) starts again and rates
  # its 10 trials, numbered on; without restarts it ends with 7 (saved) and exit status 1.
  activesense_add_exit_status_test("train_grip restarts a session whose target is lost and rates every trial" train_grip 0
                                   ARGS --seed 2 --trials 10 --processing-s 0.16 --out restarted.txt
                                   MATCH "trial  7:[^\n]*\n  training stopped early: target lost in circle\n  the session starts again \\(1 of 10 restarts\\)\n  trial  8:.*10 rated trials saved")
  activesense_add_exit_status_test("train_grip --training-restarts 0 ends the session at its lost target, with 1" train_grip 1
                                   ARGS --seed 2 --trials 10 --processing-s 0.16 --training-restarts 0 --out ended.txt
                                   MATCH "stopped early: target lost in circle\ntrain_grip: 7 rated trials saved")
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET grip_experiment)
  activesense_add_exit_status_test("grip_experiment with --ideal time and --processing-s ends with 2" grip_experiment 2
                                   ARGS --ideal time --processing-s 0.0 MATCH "cannot be given with --ideal time")
  activesense_add_exit_status_test("grip_experiment --shard without --out ends with 2" grip_experiment 2
                                   ARGS --shard 1/2 MATCH "requires --out")
  activesense_add_exit_status_test("grip_experiment --shard 3/2 ends with 2" grip_experiment 2
                                   ARGS --shard 3/2 --out unused_shard MATCH "I/N")
  activesense_add_exit_status_test("grip_experiment --merge of a folder without study.yml says which and ends with 1"
                                   grip_experiment 1 ARGS --merge no_such_shard MATCH "no_such_shard/study.yml")
  activesense_add_exit_status_test("grip_experiment --objects with an object twice ends with 2" grip_experiment 2
                                   ARGS --objects bottle,can,bottle MATCH "twice")
  activesense_add_exit_status_test("grip_experiment --series that leaves an object out of an arm ends with 2"
                                   grip_experiment 2 ARGS --series 4 MATCH "same number of series")
endif()

# The examples the documentation shows are the files as they are (so they compile); quick_start
# tracks the ViSP target to its last frame; real_robot ends with 2 on a usage error and with 1,
# naming the file, on a configuration it cannot read (no hardware needed for either).
if(ACTIVESENSE_BUILD_TESTS)
  foreach(shown "README.md:quick_start" "docs/bring-up.md:real_robot")
    string(REPLACE ":" ";" shown "${shown}")
    list(GET shown 0 doc)
    list(GET shown 1 program)
    if(TARGET ${program})
      add_test(NAME "examples: ${doc} shows ${program}.cpp as it is"
               COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/${doc}
                       -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/${program}.cpp
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_shows_source.cmake)
    endif()
  endforeach()
  activesense_add_exit_status_test("quick_start without its arguments ends with 2" quick_start 2)
  if(ACTIVESENSE_DATA_DIR AND EXISTS "${ACTIVESENSE_DATA_DIR}/visp-mire2/image.0200.pgm")
    activesense_add_exit_status_test("quick_start tracks the ViSP target to frame 200" quick_start 0
                                     ARGS "${ACTIVESENSE_DATA_DIR}/visp-mire2/image.%04d.pgm" 184 165 32 32
                                     MATCH "200 [-0-9.]+ [-0-9.]+ [0-9.]+ tracking")
  endif()
  if(TARGET real_robot)
    activesense_add_exit_status_test("real_robot without its arguments ends with 2" real_robot 2)
    activesense_add_exit_status_test("real_robot with a missing head configuration says which and ends with 1"
                                     real_robot 1 ARGS no_head.yml l.yml r.yml c.yml s.txt 1,2,30,30
                                     MATCH "no_head.yml")
  endif()
endif()

# Smoke tests of the programs: they run, and end with success.
if(ACTIVESENSE_BUILD_TESTS AND TARGET train_grip)
  add_test(NAME "examples: train_grip runs two rated trials and writes the sample file"
           COMMAND train_grip --trials 2 --out "${CMAKE_CURRENT_BINARY_DIR}/smoke_grip_samples.txt")
  set_tests_properties("examples: train_grip runs two rated trials and writes the sample file" PROPERTIES TIMEOUT 300)
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET grip_demo)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    set(name "examples: grip_demo's report of a small run: summary.json agrees with frames.csv, matplotlib draws it, cached models of other settings trained again, the recorded run read by replay_info and PyYAML, a killed recording readable")
    add_test(NAME "${name}"
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:grip_demo> -DREPLAY_INFO=$<TARGET_FILE:replay_info>
                     -DPYTHON=${Python3_EXECUTABLE} -DPLOT=${CMAKE_CURRENT_SOURCE_DIR}/python/plot_figures.py
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/smoke_grip_demo
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_grip_demo_report.cmake)
    set_tests_properties("${name}" PROPERTIES TIMEOUT 900)
  endif()
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET grip_experiment)
  set(name "examples: grip_experiment, paired, 2 series x 1 x 2 arms, loads train_grip's models, writes sane JSON figures, and two shards by scripts/slurm_experiment merge into the same")
  add_test(NAME "${name}"
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:grip_experiment>
                   -DTRAIN_GRIP=$<TARGET_FILE:train_grip> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_grip_experiment
                   -DSLURM_SCRIPT=${PROJECT_SOURCE_DIR}/scripts/slurm_experiment
                   -DFAKE_SBATCH=${PROJECT_SOURCE_DIR}/tests/support/fake_sbatch
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_grip_experiment.cmake)
  set_tests_properties("${name}" PROPERTIES TIMEOUT 600)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    set(name "examples: grip_experiment, the study's arms (wide, fixed1500, footprint, planner) and an ablation on a tuning and a test series, its figures drawn by matplotlib")
    add_test(NAME "${name}"
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:grip_experiment> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_grip_study
                     -DPYTHON=${Python3_EXECUTABLE} -DPLOT=${CMAKE_CURRENT_SOURCE_DIR}/python/plot_figures.py
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_grip_study.cmake)
    set_tests_properties("${name}" PROPERTIES TIMEOUT 900)
  endif()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(ACTIVESENSE_BUILD_TESTS AND TARGET calibrate_zoom AND Python3_Interpreter_FOUND)
  add_test(NAME "examples: calibrate_zoom builds a lens table from camera_info files, keeping their distortion"
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:calibrate_zoom> -DPYTHON=${Python3_EXECUTABLE}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/smoke_calibrate_zoom
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibrate_zoom_camera_info.cmake)
endif()
if(ACTIVESENSE_BUILD_TESTS AND TARGET calibrate_zoom AND ACTIVESENSE_DATA_DIR AND
   EXISTS "${ACTIVESENSE_DATA_DIR}/opencv-stereo")
  add_test(NAME "examples: calibrate_zoom calibrates one setting from the OpenCV chessboard samples"
           COMMAND calibrate_zoom --setting "0=${ACTIVESENSE_DATA_DIR}/opencv-stereo/left*.jpg" --board 9x6)
  set_tests_properties("examples: calibrate_zoom calibrates one setting from the OpenCV chessboard samples"
                       PROPERTIES PASS_REGULAR_EXPRESSION "13/13 +53[0-9]\\.")
  activesense_add_exit_status_test("calibrate_zoom writes a setting as a ROS camera_info file" calibrate_zoom 0
                                   ARGS --setting "0=${ACTIVESENSE_DATA_DIR}/opencv-stereo/left*.jpg" --board 9x6
                                        --write-camera-info zoom_
                                   MATCH "camera_info written to zoom_0.yaml")
endif()
if(ACTIVESENSE_BUILD_TESTS AND ACTIVESENSE_DATA_DIR AND EXISTS "${ACTIVESENSE_DATA_DIR}/coil20")
  add_test(NAME "examples: eval_pose on COIL-20 objects 1-4 writes its JSON"
           COMMAND eval_pose --data "${ACTIVESENSE_DATA_DIR}/coil20" --objects 1-4 --method both
                   --json "${CMAKE_CURRENT_BINARY_DIR}/smoke_eval_pose.json")
  activesense_add_exit_status_test("eval_pose with perturbed test views and the paper's classifier" eval_pose 0
                                   ARGS --data "${ACTIVESENSE_DATA_DIR}/coil20" --objects 1-4 --perturb --without shading align
                                   MATCH "test views perturbed.*wavelet, the paper's features, no alignment search:")
endif()
