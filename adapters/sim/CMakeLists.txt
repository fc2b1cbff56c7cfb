# The simulated robot, the embedded default (component `sim`).
activesense_add_component(sim
  SOURCES src/calibration_error.cpp src/lighting.cpp src/object_catalogue.cpp src/robot_body.cpp src/scene.cpp src/world.cpp src/devices.cpp src/operator.cpp src/turntable_training.cpp
  PUBLIC_LINK opencv_core opencv_imgproc
  DEPENDENCIES "OpenCV 4 COMPONENTS core imgproc")
# The renderer's row loops select between surfaces with comparisons and take square roots; without
# IEEE trap semantics and errno from sqrt (nothing here reads the floating-point exception flags or
# errno) GCC vectorises them. Neither option changes a result.
set_source_files_properties(src/scene.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")
