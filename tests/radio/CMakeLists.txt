# Tests labelled 'radio'.
rb5_add_test(NAME rb5_radio_tests LABEL radio
  SOURCES airtime_test.cpp cmac_test.cpp key_file_test.cpp frame_test.cpp
  LIBS rb5::radio)
