# Cross build for the robot's computer, an aarch64 Jetson Xavier NX (JetPack 5.1, Ubuntu 20.04),
# with Debian 12's g++-aarch64-linux-gnu and the :arm64 -dev packages of Debian's multiarch
# (scripts/setup.sh aarch64 installs them; scripts/build-aarch64.sh uses this file).
#
# Everything is linked statically (RB5_STATIC, cmake/rb5_static_deps.cmake): the program then runs
# on the Jetson's own Ubuntu whatever its glibc and libraries (Debian 12 builds against glibc 2.36,
# Ubuntu 20.04 has 2.31). Tests run on the build machine through qemu-user
# (CMAKE_CROSSCOMPILING_EMULATOR: ctest and gtest_discover_tests start each binary through it).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(PKG_CONFIG_EXECUTABLE aarch64-linux-gnu-pkg-config CACHE FILEPATH "pkg-config for arm64")

# Libraries and packages only from the target's multiarch folders (and the arch-independent
# header-only packages: Eigen, nlohmann-json, CLI11); programs from the build machine.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

# Baseline ARMv8-A code with GCC's generic tuning (GCC 12 has no -mtune for the Xavier's Carmel
# cores): the same binary also runs on an Orin or a Raspberry Pi 4.
# -ffp-contract=off: on aarch64 GCC fuses a*b+c into one FMA by default (x86-64 without -mfma never
# does), which changes the last bits of the geometry. With it off, the Jetson computes what the
# x86-64 CI build computes and tests, bit for bit where the tests compare exactly (docs/robot.md,
# "The Jetson").
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")

# Static: -static for every program, FindOpenSSL/FindZLIB their static variants;
# cmake/rb5_static_deps.cmake does the rest (find_library on .a only, the packages Debian ships
# only as .so).
set(RB5_STATIC ON CACHE BOOL "Link every program statically (cross build)")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")
set(OPENSSL_USE_STATIC_LIBS TRUE)
set(ZLIB_USE_STATIC_LIBS TRUE)
# Boost is used header-only: FindBoost's own search takes the native (arch-independent)
# headers, so libboost-dev:arm64 (138 MB of the same headers) is not needed.
set(Boost_NO_BOOST_CMAKE ON)

find_program(RB5_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
if(RB5_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${RB5_QEMU_AARCH64})
endif()
