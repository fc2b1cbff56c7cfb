# ROBOTIS Dynamixel Protocol 2.0 servos over a serial port: vergence (or tilt) joints and a lift
# gripper (component `dynamixel`).
activesense_add_component(dynamixel
  SOURCES src/packet.cpp src/bus.cpp src/servo_joint.cpp src/servo_gripper.cpp
  COMPONENTS serial)
