# The simulated robot, the embedded default (component `sim`).
activesense_add_component(sim
  SOURCES src/calibration_error.cpp src/lighting.cpp src/object_catalogue.cpp src/robot_body.cpp src/scene.cpp src/world.cpp src/devices.cpp src/operator.cpp src/turntable_training.cpp
  PUBLIC_LINK opencv_core opencv_imgproc
  DEPENDENCIES "OpenCV 4 COMPONENTS core imgproc")
