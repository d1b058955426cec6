cmake_minimum_required(VERSION 3.25)

# The version has one home: bl_info in the add-on's __init__.py, because Blender reads it there
# without running any code. Everything else (CMake, the manifest, the Python package, the CLI) is
# fed from it here.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/blender_addon/rovis_blender/__init__.py" _bl_version
     REGEX "^[ ]*\"version\": \\([0-9]+, [0-9]+, [0-9]+\\),")
if(NOT _bl_version MATCHES "\\(([0-9]+), ([0-9]+), ([0-9]+)\\)")
  message(FATAL_ERROR "bl_info[\"version\"] not found in blender_addon/rovis_blender/__init__.py")
endif()
set(ROVIS_VERSION "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}.${CMAKE_MATCH_3}")

project(RoVis VERSION ${ROVIS_VERSION} LANGUAGES CXX
        DESCRIPTION "Romanian text to visual speech for Blender")

option(ROVIS_BUILD_TESTS "Build the GoogleTest suites and register the test lanes" ON)
option(ROVIS_BUILD_BENCHMARKS "Build the Google Benchmark programs (not run by ctest)" ON)
option(ROVIS_BUILD_CLI "Build build/bin/rovis" ON)
option(ROVIS_BUILD_PYTHON "Build the Python module and the add-on package" ON)
option(ROVIS_BUILD_FUZZERS "Build the libFuzzer targets (clang; see scripts/fuzz)" OFF)
option(ROVIS_WARNINGS_AS_ERRORS "Turn compiler warnings into errors (CI sets this)" OFF)

# Blender embeds Debian's /usr/bin/python3; the module must be built for that interpreter.
# Pass -DPython_EXECUTABLE=... for another one (the Blender 5.2 lane does, inside its chroot).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the core is linked into the Python module
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RovisWarnings)
include(RovisEmbed)

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Utf8proc REQUIRED)
# A release (scripts/build-release) cross-builds one module per Python ABI of the Blenders it
# serves, from those Pythons' headers alone: no interpreter of the target runs here. Each entry is
# "TAG|INCLUDE_DIR|MODULE_SUFFIX[|IMPORT_LIBRARY]", for example
#   "cp313|/x/include/python3.13|.cpython-313-darwin.so"  or  "cp311|/x/include|.cp311-win_amd64.pyd|/x/libs/python311.lib"
set(ROVIS_PYTHON_TARGETS "" CACHE STRING "Cross builds: the Python ABIs to build _rovis for (see CMakeLists.txt)")
if(ROVIS_BUILD_TESTS OR (ROVIS_BUILD_PYTHON AND NOT ROVIS_PYTHON_TARGETS))
  find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
endif()
if(ROVIS_BUILD_PYTHON)
  if(ROVIS_PYTHON_TARGETS)
    set(PYBIND11_NOPYTHON ON)
  else()
    set(PYBIND11_FINDPYTHON ON)
  endif()
  find_package(pybind11 CONFIG REQUIRED)
endif()

add_subdirectory(cpp_core)
if(ROVIS_BUILD_PYTHON)
  add_subdirectory(bindings)
  add_subdirectory(blender_addon)
endif()
if(ROVIS_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(ROVIS_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
if(ROVIS_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(benchmarks)
endif()
