# Serial transport shared by the motor-controller link and the LoRa driver: a termios device with
# timeouts (SerialPort) and an openpty(3) pair for tests and emulators (PseudoTerminal).
add_library(rb5_serial STATIC serial_port.cpp pseudo_terminal.cpp)
add_library(rb5::serial ALIAS rb5_serial)
target_link_libraries(rb5_serial PUBLIC rb5::common PRIVATE rb5::options)
