# The simulated robot, the embedded default (component `sim`).
set(_activesense_sim_sources src/calibration_error.cpp src/lighting.cpp src/object_catalogue.cpp src/robot_body.cpp
    src/scene.cpp src/world.cpp src/devices.cpp src/operator.cpp src/turntable_training.cpp)
activesense_add_component(sim
  SOURCES ${_activesense_sim_sources}
  PUBLIC_LINK opencv_core opencv_imgproc
  DEPENDENCIES "OpenCV 4 COMPONENTS core imgproc")
# The renderer's row loops select between surfaces with comparisons and take square roots; without
# IEEE trap semantics and errno from sqrt (nothing here reads the floating-point exception flags or
# errno) GCC vectorises them. Neither option changes a result.
set_source_files_properties(src/scene.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")
# The sanitizer build (scripts/test) compiles at -O1, and its instrumentation keeps the
# renderer's row loops scalar; the task's and the fault matrix's tests render hundreds of stereo
# frames a run, and rendering was half their time. They link activesense_sim_fixture: in that
# build the same sources compiled without instrumentation (like a system library: ASan still
# sees the tests' and the library's memory), elsewhere activesense_sim itself; the simulator's
# own tests (test_sim) run it instrumented. Both at -O2 there. The fault matrix's run of a noisy
# camera took 16.7 s on the instrumented simulator at -O2, 22 s at -O1, 8.7 s on the fixture.
if(ACTIVESENSE_SANITIZE)
  target_compile_options(activesense_sim PRIVATE -O2)
  add_library(activesense_sim_fixture STATIC ${_activesense_sim_sources})
  target_include_directories(activesense_sim_fixture PUBLIC include)
  target_link_libraries(activesense_sim_fixture PUBLIC activesense opencv_core opencv_imgproc
                                                PRIVATE activesense_project_options)
  set_target_properties(activesense_sim_fixture PROPERTIES ACTIVESENSE_UNINSTRUMENTED ON)
  target_compile_options(activesense_sim_fixture PRIVATE -O2)
else()
  add_library(activesense_sim_fixture ALIAS activesense_sim)
endif()
