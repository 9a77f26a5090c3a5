# Static linking (RB5_STATIC, set by cmake/toolchain-aarch64.cmake) of the Debian packages whose
# CMake configs import only a shared library, or a static one without its own dependencies.
#
# Included before the find_package() calls: it defines the packages' imported targets first. The
# packages' generated configs return early when their targets already exist, so every
# CMakeLists.txt keeps linking the usual names (spdlog::spdlog, liblzf::liblzf, PkgConfig::CAIRO).
# FindOpenSSL and FindZLIB have their own static switches (set by the toolchain); FindPNG and
# pkg-config's find_library calls take the .a archives from here on (set here, not in the
# toolchain file: CMake's Linux platform file resets it after the toolchain file).
set(CMAKE_FIND_LIBRARY_SUFFIXES .a)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# fmt and spdlog: Debian ships them as .so only; both are header-only libraries as well.
find_path(RB5_FMT_INCLUDE_DIR fmt/format.h REQUIRED)
find_path(RB5_SPDLOG_INCLUDE_DIR spdlog/spdlog.h REQUIRED)
foreach(target fmt::fmt fmt::fmt-header-only)
  add_library(${target} INTERFACE IMPORTED GLOBAL)
  set_target_properties(${target} PROPERTIES INTERFACE_COMPILE_DEFINITIONS FMT_HEADER_ONLY=1
                                             INTERFACE_INCLUDE_DIRECTORIES ${RB5_FMT_INCLUDE_DIR})
endforeach()
foreach(target spdlog::spdlog spdlog::spdlog_header_only)
  add_library(${target} INTERFACE IMPORTED GLOBAL)
  set_target_properties(${target} PROPERTIES INTERFACE_COMPILE_DEFINITIONS SPDLOG_FMT_EXTERNAL
    INTERFACE_INCLUDE_DIRECTORIES ${RB5_SPDLOG_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES "Threads::Threads;fmt::fmt")
endforeach()

# liblzf: no .a, but liblzf-dev ships its two sources for embedding (/usr/src/liblzf): built
# here as a static library of its own (without rb5's warning flags: it is Debian's code).
find_path(RB5_LZF_INCLUDE_DIR lzf.h PATH_SUFFIXES liblzf REQUIRED)
find_file(RB5_LZF_C lzf_c.c PATHS /usr/src/liblzf NO_DEFAULT_PATH REQUIRED)
find_file(RB5_LZF_D lzf_d.c PATHS /usr/src/liblzf NO_DEFAULT_PATH REQUIRED)
add_library(rb5_lzf_static STATIC ${RB5_LZF_C} ${RB5_LZF_D})
target_include_directories(rb5_lzf_static PUBLIC ${RB5_LZF_INCLUDE_DIR})
foreach(target liblzf::liblzf liblzf::embed)
  add_library(${target} INTERFACE IMPORTED GLOBAL)
  set_target_properties(${target} PROPERTIES INTERFACE_LINK_LIBRARIES rb5_lzf_static)
endforeach()

# yaml-cpp: Debian 12's libyaml-cpp-dev is not Multi-Arch: same (installing the :arm64 one removes
# the native one), so scripts/build-aarch64.sh unpacks the .deb into RB5_STATIC_PREFIX instead.
find_library(RB5_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a REQUIRED
  HINTS ${RB5_STATIC_PREFIX}/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE})
find_path(RB5_YAML_CPP_INCLUDE_DIR yaml-cpp/yaml.h REQUIRED HINTS ${RB5_STATIC_PREFIX}/usr/include)
add_library(yaml-cpp STATIC IMPORTED GLOBAL)
set_target_properties(yaml-cpp PROPERTIES IMPORTED_LOCATION ${RB5_YAML_CPP_ARCHIVE}
                                          INTERFACE_INCLUDE_DIRECTORIES ${RB5_YAML_CPP_INCLUDE_DIR})
list(APPEND CMAKE_PREFIX_PATH ${RB5_STATIC_PREFIX}/usr)  # for find_package(yaml-cpp)

# cairo (src/sim, src/bench: pkg_check_modules(CAIRO ... IMPORTED_TARGET cairo)): a global
# PkgConfig::CAIRO made first with the whole `pkg-config --static` list (pixman, fontconfig,
# freetype, glib, xcb ...); pkg_check_modules keeps a target that already exists.
pkg_check_modules(RB5_CAIRO REQUIRED cairo)
add_library(PkgConfig::CAIRO INTERFACE IMPORTED GLOBAL)
set_target_properties(PkgConfig::CAIRO PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${RB5_CAIRO_STATIC_INCLUDE_DIRS}"
  INTERFACE_LINK_LIBRARIES "${RB5_CAIRO_STATIC_LIBRARIES}"
  INTERFACE_LINK_OPTIONS "${RB5_CAIRO_STATIC_LDFLAGS_OTHER}")
