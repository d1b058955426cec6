# CMake toolchain: zig's clang (PyPI's ziglang) -> linux-x64 on an old glibc, macos-arm64, macos-x64.
# Used by scripts/build-release for the dependencies and for RoVis itself. zig carries every
# target's C library headers and builds libc++ for each, so no SDK or sysroot is needed:
#   x86_64-linux-gnu.2.28   glibc 2.28 symbols at most (every official Blender's Linux baseline)
#   aarch64-macos.11.0, x86_64-macos.11.0   macOS 11 or later
# Set (as -D or in the environment):
#   ROVIS_ZIG_TARGET   one of the above
#   ROVIS_ZIG_TOOLS    a folder of wrappers for that target: cc, c++, ar, ranlib (written by the script)
#   ROVIS_DEPS_PREFIX  the cross-built dependency prefix (static libraries, headers, pkg-config files)
foreach(setting ROVIS_ZIG_TARGET ROVIS_ZIG_TOOLS ROVIS_DEPS_PREFIX)
  if(NOT DEFINED ${setting} AND DEFINED ENV{${setting}})
    set(${setting} "$ENV{${setting}}")
  endif()
  if(NOT ${setting})
    message(FATAL_ERROR "zig.cmake: set ${setting} (see the comment at the top of this file)")
  endif()
endforeach()
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES ROVIS_ZIG_TARGET ROVIS_ZIG_TOOLS ROVIS_DEPS_PREFIX)

if(ROVIS_ZIG_TARGET MATCHES "^x86_64-linux-gnu")
  set(CMAKE_SYSTEM_NAME Linux)
  set(CMAKE_SYSTEM_PROCESSOR x86_64)
elseif(ROVIS_ZIG_TARGET MATCHES "^(aarch64|x86_64)-macos")
  set(CMAKE_SYSTEM_NAME Darwin)
  if(CMAKE_MATCH_1 STREQUAL "aarch64")
    set(CMAKE_SYSTEM_PROCESSOR arm64)
  else()
    set(CMAKE_SYSTEM_PROCESSOR x86_64)
  endif()
  # The target names the minimum macOS; no SDK is looked for.
  set(CMAKE_OSX_SYSROOT "" CACHE PATH "")
  set(CMAKE_OSX_DEPLOYMENT_TARGET "" CACHE STRING "")
  set(CMAKE_OSX_ARCHITECTURES "" CACHE STRING "")
else()
  message(FATAL_ERROR "zig.cmake: unknown ROVIS_ZIG_TARGET '${ROVIS_ZIG_TARGET}'")
endif()

set(CMAKE_C_COMPILER   "${ROVIS_ZIG_TOOLS}/cc")
set(CMAKE_CXX_COMPILER "${ROVIS_ZIG_TOOLS}/c++")
set(CMAKE_AR           "${ROVIS_ZIG_TOOLS}/ar" CACHE FILEPATH "")
set(CMAKE_RANLIB       "${ROVIS_ZIG_TOOLS}/ranlib" CACHE FILEPATH "")
set(CMAKE_FIND_ROOT_PATH "${ROVIS_DEPS_PREFIX}")
set(CMAKE_PREFIX_PATH "${ROVIS_DEPS_PREFIX}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
