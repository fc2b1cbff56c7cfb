# FLIR (Directed Perception) pan-tilt units over a serial port (component `ptu`).
activesense_add_component(ptu SOURCES src/ptu_protocol.cpp src/ptu_joint.cpp COMPONENTS serial)
