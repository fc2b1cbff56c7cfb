# libFuzzer targets, one per parser (docs/reliability.md), with AddressSanitizer and UBSan. ctest
# (label fuzz) replays each target's committed corpus (its seeds and every reproducer found), then
# fuzzes it for ACTIVESENSE_FUZZ_RUNS inputs from that corpus with a fixed seed, from an emptied
# work corpus: the same inputs on every machine, so that a test fails for a change of the code,
# never for a draw (-max_total_time only guards against a run that hangs; scripts/fuzz fuzzes
# with fresh seeds for as long as asked). New inputs go to the build tree, never into the source
# tree.
set(ACTIVESENSE_FUZZ_RUNS 10000 CACHE STRING "How many inputs ctest fuzzes each target with (seed 1)")
set(_activesense_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# activesense_add_fuzzer(<name> [RUNS <n>] [libraries...]): fuzz_<name> from <name>.cpp, its
# corpus in corpus/<name>, fuzzed for ACTIVESENSE_FUZZ_RUNS inputs or RUNS (a target slower per
# input). The adapter libraries it links carry libFuzzer's coverage instrumentation, so that
# their parsers guide the fuzzing.
function(activesense_add_fuzzer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "RUNS" "")
  set(runs ${ACTIVESENSE_FUZZ_RUNS})
  if(arg_RUNS)
    set(runs ${arg_RUNS})
  endif()
  foreach(library IN LISTS arg_UNPARSED_ARGUMENTS)
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  add_executable(fuzz_${name} ${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE activesense activesense_project_options ${arg_UNPARSED_ARGUMENTS})
  target_include_directories(fuzz_${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_options(fuzz_${name} PRIVATE ${_activesense_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${_activesense_fuzz_flags})
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set(work "${CMAKE_CURRENT_BINARY_DIR}/work/${name}")
  file(MAKE_DIRECTORY "${work}/corpus")
  set(fuzzes "fuzz: ${name}, ${runs} inputs from seed 1")
  add_test(NAME "fuzz: ${name} replays its corpus" COMMAND fuzz_${name} -runs=0 "${corpus}")
  add_test(NAME "fuzz: ${name} work corpus emptied"
           COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\"" sh "${work}/corpus")
  add_test(NAME "${fuzzes}"
           COMMAND fuzz_${name} -seed=1 -runs=${runs} -max_total_time=900 -timeout=20
                   -print_final_stats=1 "-artifact_prefix=${work}/" "${work}/corpus" "${corpus}")
  set_tests_properties("fuzz: ${name} work corpus emptied" PROPERTIES FIXTURES_SETUP fuzz_${name}_work)
  set_tests_properties("${fuzzes}" PROPERTIES FIXTURES_REQUIRED fuzz_${name}_work)
  set_tests_properties("fuzz: ${name} replays its corpus" "fuzz: ${name} work corpus emptied" "${fuzzes}"
                       PROPERTIES LABELS fuzz)
endfunction()

activesense_add_fuzzer(wavelet_model)
activesense_add_fuzzer(lens_file)
activesense_add_fuzzer(camera_info)
activesense_add_fuzzer(grip_samples)
if(TARGET activesense_replay)
  activesense_add_fuzzer(run_metadata activesense_replay)
  activesense_add_fuzzer(run_log activesense_replay)
endif()
if(TARGET activesense_head)
  activesense_add_fuzzer(head_config activesense_head)
  activesense_add_fuzzer(ptu_replies activesense_ptu)
  activesense_add_fuzzer(dynamixel_packets activesense_dynamixel)
endif()

# The ROS bag reader with the message conversions it decodes through. The sanitizer build leaves
# the ros component out (its 14 sources, programs and tests took 10.5 min to build sanitized on
# 2 cores); its three sources the reader needs are compiled into this target (about 25 s).
# librosbag opens each input as a file: about 40 inputs a second (a YAML target: thousands), so
# CI fuzzes it for 1000.
if(TARGET activesense_ros)
  activesense_add_fuzzer(bag RUNS 1000 activesense_ros)
  return()
endif()
include(ActiveSenseFindRos)
activesense_find_ros(_activesense_fuzz_ros roscpp rosbag roslz4 cv_bridge std_msgs sensor_msgs geometry_msgs
                     nav_msgs trajectory_msgs)
if(_activesense_fuzz_ros_FOUND)
  set(ros_sources "${PROJECT_SOURCE_DIR}/adapters/ros/src")
  add_library(activesense_fuzz_bag_reader STATIC "${ros_sources}/bag_replay.cpp" "${ros_sources}/conversions.cpp"
                                                 "${ros_sources}/joint_topics.cpp")
  target_include_directories(activesense_fuzz_bag_reader PUBLIC "${PROJECT_SOURCE_DIR}/adapters/ros/include")
  target_include_directories(activesense_fuzz_bag_reader SYSTEM PUBLIC ${_activesense_fuzz_ros_INCLUDE_DIRS})
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
  find_package(BZip2 REQUIRED)
  target_link_libraries(activesense_fuzz_bag_reader PUBLIC activesense opencv_core opencv_imgproc opencv_imgcodecs
                                                           ${_activesense_fuzz_ros_LIBRARIES} ${BZIP2_LIBRARIES}
                                                    PRIVATE activesense_project_options)
  activesense_add_fuzzer(bag RUNS 1000 activesense_fuzz_bag_reader)
else()
  message(STATUS "ActiveSense: fuzz_bag not built (ROS 1 package ${_activesense_fuzz_ros_MISSING} not found)")
endif()

