# A head configuration (adapters/head/include/activesense/head/head_config.hpp): the paper's
# stereo head with a FLIR PTU's tilt axis and two Dynamixel X-series servos as the vergence
# axes. Adjust ports, servo ids, signs and offsets to your robot (docs/bring-up.md), then run
#   build/release/examples/head_bringup examples/config/head.yml
format: activesense-head
format_version: 1
baseline_m: 0.30
tilt_min_deg: -45
tilt_max_deg: 30
vergence_min_deg: -30
vergence_max_deg: 30
ptu: { port: "/dev/ttyUSB0", baud_rate: 9600, reply_timeout_ms: 500 }
dynamixel: { port: "/dev/ttyUSB1", baud_rate: 1000000, reply_timeout_ms: 100 }
tilt: { device: ptu, axis: tilt, sign: 1, offset_deg: 0 }
vergence_left: { device: dynamixel, id: 1, sign: 1, offset_deg: 0 }
vergence_right: { device: dynamixel, id: 2, sign: -1, offset_deg: 0 }
