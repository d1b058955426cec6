# A small static build of libespeak-ng 1.52 for release builds (scripts/build-release), copied over
# the top-level CMakeLists.txt of Debian's espeak-ng_1.52.0+dfsg source. Upstream's own CMake
# build compiles the whole espeak-ng-data by running the espeak-ng it just built, which a cross
# build cannot do; this one builds the library only (klatt + speechPlayer; no mbrola, no async,
# no audio output, no sonic). With -DESPEAK_PROGRAM=ON (a native host build) it also builds the
# espeak-ng program, which scripts/build-release runs to compile the Romanian data.
cmake_minimum_required(VERSION 3.16)
project(espeak-ng-static VERSION 1.52.0 LANGUAGES C CXX)
option(ESPEAK_PROGRAM "Also build the espeak-ng program (for compiling data on the host)" OFF)
set(E ${CMAKE_CURRENT_SOURCE_DIR})
set(G ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Public headers with the Windows dllimport/dllexport branch switched off: the library is static
# and linked into _rovis.pyd, which must not export espeak-ng's API.
foreach(h espeak_ng.h speak_lib.h encoding.h)
  file(READ ${E}/src/include/espeak-ng/${h} t)
  string(REPLACE "#if defined(_WIN32) || defined(_WIN64)" "#if 0 /* static build: no dllimport */" t "${t}")
  file(WRITE ${G}/include/espeak-ng/${h} "${t}")
endforeach()
file(WRITE ${G}/config.h "#define HAVE_MKSTEMP 1\n#define USE_ASYNC 0\n#define USE_KLATT 1\n#define USE_LIBPCAUDIO 0\n"
     "#define USE_LIBSONIC 0\n#define USE_MBROLA 0\n#define USE_SPEECHPLAYER 1\n#define PACKAGE_VERSION \"${PROJECT_VERSION}\"\n")
set(L src/libespeak-ng)
add_library(espeak-ng STATIC
  src/ucd-tools/src/case.c src/ucd-tools/src/categories.c src/ucd-tools/src/ctype.c
  src/ucd-tools/src/proplist.c src/ucd-tools/src/scripts.c src/ucd-tools/src/tostring.c
  ${L}/common.c ${L}/mnemonics.c ${L}/error.c ${L}/ieee80.c ${L}/compiledata.c ${L}/compiledict.c
  ${L}/dictionary.c ${L}/encoding.c ${L}/intonation.c ${L}/langopts.c ${L}/numbers.c ${L}/phoneme.c
  ${L}/phonemelist.c ${L}/readclause.c ${L}/setlengths.c ${L}/soundicon.c ${L}/spect.c ${L}/ssml.c
  ${L}/synthdata.c ${L}/synthesize.c ${L}/tr_languages.c ${L}/translate.c ${L}/translateword.c
  ${L}/voices.c ${L}/wavegen.c ${L}/speech.c ${L}/espeak_api.c ${L}/synth_mbrola.c ${L}/klatt.c
  ${L}/sPlayer.c $<TARGET_OBJECTS:speechplayer>)
# speechPlayer's C++ apart: espeak-ng's compat headers #define toupper and tolower, which breaks
# libc++'s <locale> (zig's builds).
add_library(speechplayer OBJECT src/speechPlayer/src/frame.cpp src/speechPlayer/src/speechPlayer.cpp
  src/speechPlayer/src/speechWaveGenerator.cpp)
target_include_directories(speechplayer PRIVATE src/speechPlayer/src)
target_compile_options(speechplayer PRIVATE -w)
target_include_directories(espeak-ng PRIVATE ${G} ${G}/include src/include src/include/compat
  src/ucd-tools/src/include src/speechPlayer/include ${L})
# PATH_ESPEAK_DATA is only the last fallback: RoVis passes the folder beside its module.
target_compile_definitions(espeak-ng PRIVATE PATH_ESPEAK_DATA="espeak-ng-data" _CRT_SECURE_NO_WARNINGS)
target_compile_options(espeak-ng PRIVATE $<$<COMPILE_LANGUAGE:C>:-std=gnu99> -fwrapv -w)
install(TARGETS espeak-ng ARCHIVE DESTINATION lib)
install(DIRECTORY ${G}/include/espeak-ng DESTINATION include)
install(CODE [[
  file(WRITE "${CMAKE_INSTALL_PREFIX}/lib/pkgconfig/espeak-ng.pc"
"prefix=${CMAKE_INSTALL_PREFIX}\nlibdir=\${prefix}/lib\nincludedir=\${prefix}/include\n\nName: espeak-ng\nDescription: espeak-ng 1.52 (static)\nVersion: 1.52.0\nLibs: -L\${libdir} -lespeak-ng\nLibs.private: -lstdc++ -lm\nCflags: -I\${includedir}\n")
]])
if(ESPEAK_PROGRAM)
  add_executable(espeak-ng-bin src/espeak-ng.c)
  set_target_properties(espeak-ng-bin PROPERTIES OUTPUT_NAME espeak-ng)
  target_include_directories(espeak-ng-bin PRIVATE ${G} ${G}/include src/include src/include/compat)
  target_compile_options(espeak-ng-bin PRIVATE -w)
  target_link_libraries(espeak-ng-bin PRIVATE espeak-ng m stdc++)
  install(TARGETS espeak-ng-bin RUNTIME DESTINATION bin)
endif()
