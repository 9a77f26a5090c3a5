# Precompiled headers (RB5_PCH): the third-party headers that most translation units parse.
# Eigen/Core comes with src/common/geometry.hpp into about 140 of the 230 TUs, GoogleTest into
# every test TU. Precompiled, they take a library TU's front end 1.3 s less CPU on average and
# a test TU's compile 2.1 s less (ASan flags, docs/testing.md); loading the precompiled form
# costs 1.1-1.5 s of that back in every TU that gets it, so nlohmann-json (40 TUs) and
# GoogleMock (5 TUs) stay out: too few TUs use them.
# Two shared headers, one for the libraries and programs and one for the test suites (adding
# GoogleTest), are each compiled once per build tree and reused by every rb5 target (REUSE_FROM),
# so no target pays for its own.
#
# Applied by rb5_use_precompiled_headers() at the end of the top-level CMakeLists.txt to every
# GCC-built C++20 target that links rb5::options (new targets get it without a line of their
# own); the firmware core (C++17, no exceptions) and the fuzz targets keep their own flags. Off
# by default under ccache, which cannot cache a TU that uses a precompiled header without extra
# sloppiness settings; the headers are then parsed as before. A header missing from a TU's own
# #include list compiles with the PCH but not without: the ccache builds (RB5_PCH=OFF) and the
# clang fuzz build catch that.

set(rb5_pch_default ON)
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache" OR "$ENV{CMAKE_CXX_COMPILER_LAUNCHER}" MATCHES
                                                    "ccache")
  set(rb5_pch_default OFF)
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(rb5_pch_default OFF)
endif()
option(RB5_PCH "Precompiled headers: the C++ standard library, Eigen, GoogleTest (GCC, no ccache)"
       ${rb5_pch_default})

set(rb5_pch_common_headers
  <algorithm> <array> <chrono> <cmath> <cstddef> <cstdint> <cstdio> <filesystem> <fstream>
  <functional> <limits> <memory> <optional> <sstream> <stdexcept> <string> <vector>
  <Eigen/Core>)

function(rb5_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    rb5_collect_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

function(rb5_use_precompiled_headers)
  if(NOT RB5_PCH)
    return()
  endif()
  set(host_source ${CMAKE_SOURCE_DIR}/cmake/rb5_pch_host.cpp)
  add_library(rb5_pch_lib OBJECT ${host_source})
  target_link_libraries(rb5_pch_lib PRIVATE rb5::options Eigen3::Eigen)
  target_precompile_headers(rb5_pch_lib PRIVATE ${rb5_pch_common_headers})
  if(TARGET GTest::gtest)
    add_library(rb5_pch_test OBJECT ${host_source})
    target_link_libraries(rb5_pch_test PRIVATE rb5::options Eigen3::Eigen GTest::gtest)
    target_precompile_headers(rb5_pch_test PRIVATE ${rb5_pch_common_headers} <gtest/gtest.h>)
  endif()
  rb5_collect_targets(${CMAKE_SOURCE_DIR} targets)
  foreach(t IN LISTS targets)
    if(t MATCHES "^rb5_pch_")
      continue()
    endif()
    get_target_property(type ${t} TYPE)
    if(NOT type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
      continue()
    endif()
    get_target_property(libs ${t} LINK_LIBRARIES)
    get_target_property(std ${t} CXX_STANDARD)
    get_target_property(options ${t} COMPILE_OPTIONS)
    # Not rb5's (the static build's liblzf), or with flags of its own (the firmware core: C++17,
    # no exceptions; a fuzz target).
    if(NOT "rb5::options" IN_LIST libs OR (std AND NOT std EQUAL 20))
      continue()
    endif()
    if("-fno-exceptions" IN_LIST options OR options MATCHES "fuzzer")
      continue()
    endif()
    # The header's own include path, for a TU that finds the precompiled form unusable and
    # parses the header as text instead.
    target_include_directories(${t} SYSTEM PRIVATE
      $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>)
    if(TARGET rb5_pch_test AND "GTest::gtest_main" IN_LIST libs)
      target_precompile_headers(${t} REUSE_FROM rb5_pch_test)
    else()
      target_precompile_headers(${t} REUSE_FROM rb5_pch_lib)
    endif()
  endforeach()
endfunction()
