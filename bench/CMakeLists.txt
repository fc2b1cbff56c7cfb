# Google Benchmark microbenchmarks; built with ACTIVESENSE_BUILD_BENCHMARKS, never run by ctest.
# Each benchmark that has a peer runs it in the same binary on the same input.
find_package(benchmark REQUIRED)

function(activesense_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE activesense benchmark::benchmark activesense_project_options)
endfunction()

activesense_add_benchmark(bench_core bench_core.cpp)

find_package(OpenCV 4 REQUIRED COMPONENTS video)
activesense_add_benchmark(bench_estimation bench_estimation.cpp)
target_link_libraries(bench_estimation PRIVATE opencv_video)

activesense_add_benchmark(bench_grip bench_grip.cpp)
activesense_add_benchmark(bench_zoom bench_zoom.cpp)

activesense_add_benchmark(bench_vision bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE opencv_video)
target_include_directories(bench_vision PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(bench_vision PRIVATE ACTIVESENSE_DATA_DIR="${ACTIVESENSE_DATA_DIR}")
# ViSP (GPL-2, Debian's libvisp-dev) is an optional peer of this benchmark only: nothing of it
# enters the library, its adapters or their install.
find_package(VISP 3 QUIET COMPONENTS visp_core visp_tt)
if(VISP_FOUND)
  target_include_directories(bench_vision SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  target_link_libraries(bench_vision PRIVATE ${VISP_LIBRARIES})
  target_compile_definitions(bench_vision PRIVATE ACTIVESENSE_HAVE_VISP)
  message(STATUS "ActiveSense: ViSP ${VISP_VERSION} found, bench_vision runs its template tracker as a peer")
else()
  message(STATUS "ActiveSense: ViSP not found, bench_vision runs without its peer")
endif()

if(TARGET activesense_sim)
  activesense_add_benchmark(bench_sim bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE activesense_sim)
  activesense_add_benchmark(bench_task bench_task.cpp)
  target_link_libraries(bench_task PRIVATE activesense_sim)
endif()

activesense_add_benchmark(bench_classify bench_classify.cpp)
target_include_directories(bench_classify PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(bench_classify PRIVATE ACTIVESENSE_DATA_DIR="${ACTIVESENSE_DATA_DIR}")
