# The head configuration file and the head it describes, on PTU and Dynamixel joints
# (component `head`).
activesense_add_component(head
  SOURCES src/head_config.cpp src/limit_sweep.cpp
  COMPONENTS serial ptu dynamixel
  PUBLIC_LINK opencv_core
  DEPENDENCIES "OpenCV 4 COMPONENTS core")
