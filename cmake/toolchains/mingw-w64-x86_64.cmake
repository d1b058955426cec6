# CMake toolchain: Debian 12's MinGW-w64 (GCC 12, posix threads) -> windows-x64.
# Used by scripts/build-release for the dependencies and for RoVis itself. The dependency prefix
# (static libraries, headers, pkg-config files) comes from ROVIS_DEPS_PREFIX (a -D or the
# environment). Everything links -static (libgcc, libstdc++, winpthread), so _rovis.pyd and
# rovis.exe need no MinGW DLLs beside them. try_run programs run under Wine.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR AMD64)
set(CMAKE_C_COMPILER   x86_64-w64-mingw32-gcc-posix)
set(CMAKE_CXX_COMPILER x86_64-w64-mingw32-g++-posix)
set(CMAKE_RC_COMPILER  x86_64-w64-mingw32-windres)
set(CMAKE_AR           /usr/bin/x86_64-w64-mingw32-gcc-ar-posix CACHE FILEPATH "")
set(CMAKE_RANLIB       /usr/bin/x86_64-w64-mingw32-gcc-ranlib-posix CACHE FILEPATH "")
if(NOT DEFINED ROVIS_DEPS_PREFIX AND DEFINED ENV{ROVIS_DEPS_PREFIX})
  set(ROVIS_DEPS_PREFIX "$ENV{ROVIS_DEPS_PREFIX}")
endif()
if(NOT ROVIS_DEPS_PREFIX)
  message(FATAL_ERROR "mingw-w64-x86_64.cmake: set ROVIS_DEPS_PREFIX (the cross-built dependency prefix)")
endif()
# try_compile projects get it too
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES ROVIS_DEPS_PREFIX)
set(CMAKE_FIND_ROOT_PATH /usr/x86_64-w64-mingw32 "${ROVIS_DEPS_PREFIX}")
set(CMAKE_PREFIX_PATH "${ROVIS_DEPS_PREFIX}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_EXE_LINKER_FLAGS_INIT    "-static")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-static")
set(CMAKE_MODULE_LINKER_FLAGS_INIT "-static")
set(CMAKE_CROSSCOMPILING_EMULATOR /usr/lib/wine/wine64)
