# libFuzzer targets, built with clang when RB5_FUZZ=ON. scripts/test.sh runs every fuzz_* program
# in this build folder for a fixed time budget, with seeds from fuzz/seeds/<name>/ when present.
add_custom_target(rb5_fuzz_all)

# rb5_add_fuzzer(NAME fuzz_x SOURCES a.cpp LIBS lib ...)
function(rb5_add_fuzzer)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${F_NAME} ${F_SOURCES})
  target_compile_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${F_NAME} PRIVATE ${F_LIBS} rb5::options)
  add_dependencies(rb5_fuzz_all ${F_NAME})
endfunction()

add_subdirectory(drive)
add_subdirectory(radio)
add_subdirectory(station)
