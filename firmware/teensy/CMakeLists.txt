# Placeholder: the Teensy 4.0 firmware core and its host emulator (motor-controller issue).
