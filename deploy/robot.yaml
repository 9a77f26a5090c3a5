# /etc/rb5/robot.yaml on the Jetson (deploy/rb5.service starts `rb5 robot --config` on it).
# Every key with its default: `rb5 robot --config /etc/rb5/robot.yaml --print-config`; the key
# tables: docs/robot.md ("Configuration") and README ("Configuration") for the core's keys.
# A wrong or unknown key stops the program with an error naming the key and this file
# (journalctl -u rb5).
robot_io:
  serial_device: /dev/rb5-teensy     # deploy/99-rb5.rules; the Teensy's USB serial
  serial_baud: 115200                # ignored over USB, used over the UART (RB5_LINK_UART)
  radio: rn2903                      # none, rn2903, udp
  radio_device: /dev/rb5-lora        # the RN2903's UART (deploy/99-rb5.rules)
  radio_baud: 57600                  # the RN2903's fixed rate
  key_file: /etc/rb5/link.key        # `rb5 radio keygen`; the same file at the base station
  robot_id: 1                        # as configured at the base station
  estop_latch_file: /var/lib/rb5/estop.latch  # an e-stop stays latched across restarts
  control_rate_hz: 20
  telemetry_interval_s: 2.0
# The core's keys (robot size and limits, camera mounting, perception, planning, control,
# explorer) default to the paper's robot and a D435 at 0.45 m, pitched 13 degrees down; set those
# that differ on your robot, for example:
# robot: {max_speed_mps: 0.5}
# camera: {extrinsics: {x_m: 0.25, z_m: 0.45, pitch_down_rad: 0.2269}}
