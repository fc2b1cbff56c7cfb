# Recording and replaying runs (component `replay`).
activesense_add_component(replay
  SOURCES src/run_format.cpp src/recorder.cpp src/player.cpp
  PUBLIC_LINK opencv_core opencv_imgcodecs
  DEPENDENCIES "OpenCV 4 COMPONENTS core imgcodecs")
