# Warning and sanitizer flags shared by every rb5 target (link rb5::options).
add_library(rb5_options INTERFACE)
add_library(rb5::options ALIAS rb5_options)
target_compile_options(rb5_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(RB5_WERROR)
  target_compile_options(rb5_options INTERFACE -Werror)
endif()
if(RB5_SANITIZE)
  target_compile_options(rb5_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(rb5_options INTERFACE -fsanitize=address,undefined)
endif()

# rb5_add_test(NAME name LABEL label [label ...] SOURCES a.cpp ... LIBS lib ...)
# One GoogleTest executable whose tests are registered with CTest under the given labels (an
# area such as `radio`, plus `safety` for the fault-injection suites).
function(rb5_add_test)
  cmake_parse_arguments(T "" "NAME" "LABEL;SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock rb5::options)
  target_compile_definitions(${T_NAME} PRIVATE RB5_SHARED_DATA_DIR="${RB5_SHARED_DATA_DIR}"
                                               RB5_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests flattens a list-valued LABELS; set them after discovery instead.
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_labels.cmake)
  file(WRITE ${labels_file} "foreach(test IN LISTS ${T_NAME}_TESTS)\n"
                            "  set_tests_properties(\"\${test}\" PROPERTIES LABELS \"${T_LABEL}\")\n"
                            "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endfunction()

# rb5_program_path(VAR target): the path by which a test starts the program `target` (posix_spawn,
# a test script). Natively the program's file; in a cross build with an emulator (the aarch64 one
# under qemu-user) a wrapper script that runs it through the emulator, since the build machine's
# kernel cannot start a foreign binary by itself.
function(rb5_program_path var target)
  if(NOT CMAKE_CROSSCOMPILING_EMULATOR)
    set(${var} "$<TARGET_FILE:${target}>" PARENT_SCOPE)
    return()
  endif()
  set(wrapper ${CMAKE_BINARY_DIR}/emulated/${target})
  get_property(done GLOBAL PROPERTY rb5_program_path_${target})
  if(NOT done)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
    file(GENERATE OUTPUT ${wrapper}
      CONTENT "#!/bin/sh\nexec ${emulator} \"$<TARGET_FILE:${target}>\" \"$@\"\n"
      FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
                       WORLD_EXECUTE)
    set_property(GLOBAL PROPERTY rb5_program_path_${target} TRUE)
  endif()
  set(${var} ${wrapper} PARENT_SCOPE)
endfunction()
