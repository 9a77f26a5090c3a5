# Tests labelled 'drive': serial transport, motor protocol, firmware core, host link, emulator.
rb5_add_test(NAME rb5_serial_test LABEL drive SOURCES serial_port_test.cpp LIBS rb5::serial)
