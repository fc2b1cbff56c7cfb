# libFuzzer targets, one per parser (docs/reliability.md), with AddressSanitizer and UBSan. ctest
# (label fuzz) replays each target's committed corpus (its seeds and every reproducer found), then
# fuzzes it for ACTIVESENSE_FUZZ_RUNS inputs from that corpus with a fixed seed, from an emptied
# work corpus: the same inputs on every machine, so that a test fails for a change of the code,
# never for a draw (-max_total_time only guards against a run that hangs; scripts/fuzz fuzzes
# with fresh seeds for as long as asked). New inputs go to the build tree, never into the source
# tree.
set(ACTIVESENSE_FUZZ_RUNS 10000 CACHE STRING "How many inputs ctest fuzzes each target with (seed 1)")
set(_activesense_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# activesense_add_fuzzer(<name> [libraries...]): fuzz_<name> from <name>.cpp, its corpus in
# corpus/<name>. The adapter libraries it links carry libFuzzer's coverage instrumentation, so
# that their parsers guide the fuzzing.
function(activesense_add_fuzzer name)
  foreach(library IN LISTS ARGN)
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  add_executable(fuzz_${name} ${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE activesense activesense_project_options ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_options(fuzz_${name} PRIVATE ${_activesense_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${_activesense_fuzz_flags})
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set(work "${CMAKE_CURRENT_BINARY_DIR}/work/${name}")
  file(MAKE_DIRECTORY "${work}/corpus")
  set(fuzzes "fuzz: ${name}, ${ACTIVESENSE_FUZZ_RUNS} inputs from seed 1")
  add_test(NAME "fuzz: ${name} replays its corpus" COMMAND fuzz_${name} -runs=0 "${corpus}")
  add_test(NAME "fuzz: ${name} work corpus emptied"
           COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\"" sh "${work}/corpus")
  add_test(NAME "${fuzzes}"
           COMMAND fuzz_${name} -seed=1 -runs=${ACTIVESENSE_FUZZ_RUNS} -max_total_time=900 -timeout=20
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
