# The byte transport beneath the serial device protocols, and a termios serial port
# (component `serial`; used by `ptu` and `dynamixel`).
activesense_add_component(serial SOURCES src/serial_port.cpp)
