# One static library per stage of the data flow (see README.md). Each links only the stages it
# reads from, so the linker keeps the dependency graph honest:
#   core <- text <- phonology <- coarticulation <- tracks <- io
#   core <- deform (GLM)
function(rovis_stage_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINKS;PRIVATE_LINKS" ${ARGN})
  add_library(rovis_${name} STATIC ${ARG_SOURCES})
  add_library(rovis::${name} ALIAS rovis_${name})
  target_include_directories(rovis_${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_compile_features(rovis_${name} PUBLIC cxx_std_20)
  target_link_libraries(rovis_${name} PUBLIC ${ARG_LINKS} PRIVATE ${ARG_PRIVATE_LINKS})
  rovis_set_warnings(rovis_${name})
endfunction()

rovis_stage_library(core SOURCES src/core/error.cpp src/core/files.cpp src/core/limits.cpp src/core/tsv.cpp src/core/version.cpp
  PRIVATE_LINKS utf8proc::utf8proc ${CMAKE_DL_LIBS})  # dladdr finds the module's folder (files.hpp)
target_compile_definitions(rovis_core PRIVATE ROVIS_VERSION_STRING="${PROJECT_VERSION}")
file(GLOB ROVIS_DATA_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/data/*.tsv")
# The fourth-conjugation verbs' infinitives, derived at build time from Debian's hunspell-ro
# dictionary by cmake/hunspell_verbs.py (cpp_core/data/README.md: how, and its licence). The list
# is written in the build tree, never in git. Cross builds run the build machine's python3 on
# the build machine's dictionary: the list is data, the same for every platform.
set(ROVIS_HUNSPELL_RO_DIC "/usr/share/hunspell/ro_RO.dic" CACHE FILEPATH
    "hunspell-ro's Romanian dictionary (its .aff beside it), from which the build derives its verb list")
get_filename_component(ROVIS_HUNSPELL_RO_DIR "${ROVIS_HUNSPELL_RO_DIC}" DIRECTORY)
get_filename_component(ROVIS_HUNSPELL_RO_NAME "${ROVIS_HUNSPELL_RO_DIC}" NAME_WE)
set(ROVIS_HUNSPELL_RO_AFF "${ROVIS_HUNSPELL_RO_DIR}/${ROVIS_HUNSPELL_RO_NAME}.aff")
if(NOT EXISTS "${ROVIS_HUNSPELL_RO_DIC}" OR NOT EXISTS "${ROVIS_HUNSPELL_RO_AFF}")
  message(FATAL_ERROR "RoVis derives its Romanian verb list from hunspell-ro's dictionary, and "
    "${ROVIS_HUNSPELL_RO_DIC} or ${ROVIS_HUNSPELL_RO_AFF} is missing. Install it (Debian: "
    "apt-get install hunspell-ro; scripts/bootstrap does) or give -DROVIS_HUNSPELL_RO_DIC=/path/to/ro_RO.dic "
    "(cpp_core/data/README.md).")
endif()
find_program(ROVIS_DATA_PYTHON NAMES python3 python DOC "The build machine's Python 3, which derives the verb list")
if(NOT ROVIS_DATA_PYTHON)
  message(FATAL_ERROR "RoVis needs python3 on the build machine to derive its verb list from hunspell-ro")
endif()
set(ROVIS_HUNSPELL_VERBS "${CMAKE_CURRENT_BINARY_DIR}/generated/hunspell_verbs.tsv")
add_custom_command(OUTPUT "${ROVIS_HUNSPELL_VERBS}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/generated"
  COMMAND "${ROVIS_DATA_PYTHON}" "${PROJECT_SOURCE_DIR}/cmake/hunspell_verbs.py"
          "${ROVIS_HUNSPELL_RO_DIC}" "${ROVIS_HUNSPELL_RO_AFF}" "${ROVIS_HUNSPELL_VERBS}"
  DEPENDS "${ROVIS_HUNSPELL_RO_DIC}" "${ROVIS_HUNSPELL_RO_AFF}" "${PROJECT_SOURCE_DIR}/cmake/hunspell_verbs.py"
  COMMENT "Deriving hunspell_verbs.tsv from ${ROVIS_HUNSPELL_RO_DIC}" VERBATIM)
rovis_embed_data(TARGET rovis_core FILES ${ROVIS_DATA_FILES} "${ROVIS_HUNSPELL_VERBS}")

rovis_stage_library(text SOURCES src/text/normalize.cpp src/text/markup.cpp src/text/numbers.cpp
  LINKS rovis::core PRIVATE_LINKS utf8proc::utf8proc)
rovis_stage_library(phonology SOURCES src/phonology/letter_classes.cpp src/phonology/phonemize.cpp
  LINKS rovis::text PRIVATE_LINKS utf8proc::utf8proc)
rovis_stage_library(coarticulation
  SOURCES src/coarticulation/dominance.cpp src/coarticulation/inventory.cpp src/coarticulation/timing.cpp
          src/coarticulation/context_rules.cpp
  LINKS rovis::phonology)
rovis_stage_library(tracks SOURCES src/tracks/track.cpp src/tracks/animation.cpp src/tracks/expressions.cpp
  src/tracks/keys.cpp src/tracks/passages.cpp LINKS rovis::coarticulation)
rovis_stage_library(deform SOURCES src/deform/blendshape.cpp src/deform/mesh.cpp src/deform/head_geometry.cpp
  src/deform/head_landmarks.cpp src/deform/head_section.cpp
  src/deform/articulation.cpp src/deform/emotion_mask.cpp
  src/deform/circular.cpp src/deform/circular_kernel.cpp
  src/deform/wolf_head.cpp
  LINKS rovis::core glm::glm)
# The circular bake's loop a second time for AVX2 + FMA, picked at run time (Debian's baseline is
# SSE2). GCC and Clang on x86-64 only: elsewhere the baseline loop runs.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(rovis_deform PRIVATE src/deform/circular_kernel_avx2.cpp)
  set_source_files_properties(src/deform/circular_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  target_compile_definitions(rovis_deform PRIVATE ROVIS_HAVE_AVX2_KERNEL=1)
endif()
# Sound: synthesis (libespeak-ng), audio files (libsndfile, libsamplerate), features (FFTW) and
# alignment to a recording. It times the engine, so it sits beside io, after tracks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROVIS_AUDIO REQUIRED IMPORTED_TARGET espeak-ng sndfile samplerate fftw3f)
# Forced alignment of human speech: PocketSphinx's HMM decoder with CMU Sphinx's US English
# acoustic model (Debian's pocketsphinx-en-us, BSD-2), used cross-language (docs/audio.md).
pkg_check_modules(ROVIS_ASR REQUIRED pocketsphinx)
pkg_get_variable(ROVIS_ASR_MODELDIR pocketsphinx modeldir)
set(ROVIS_ACOUSTIC_MODEL_DIR "${ROVIS_ASR_MODELDIR}/en-us/en-us" CACHE PATH "The acoustic model rovis align uses by default")
add_library(rovis_asr INTERFACE)
find_library(ROVIS_POCKETSPHINX_LIBRARY pocketsphinx HINTS ${ROVIS_ASR_LIBRARY_DIRS} REQUIRED)
if(ROVIS_ASR_VERSION MATCHES "prealpha")
  # Debian 12's 5prealpha API, with sphinxbase. Both .pc files name include folders that do not
  # exist (sphinxbase's headers are under the multiarch folder), so the paths are found here.
  find_path(ROVIS_POCKETSPHINX_INCLUDE pocketsphinx.h PATH_SUFFIXES pocketsphinx REQUIRED)
  find_path(ROVIS_SPHINXBASE_INCLUDE sphinxbase/err.h PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE} REQUIRED)
  find_library(ROVIS_SPHINXBASE_LIBRARY sphinxbase REQUIRED)
  target_include_directories(rovis_asr INTERFACE "${ROVIS_POCKETSPHINX_INCLUDE}" "${ROVIS_SPHINXBASE_INCLUDE}"
                                                 "${ROVIS_SPHINXBASE_INCLUDE}/sphinxbase")
  target_link_libraries(rovis_asr INTERFACE "${ROVIS_POCKETSPHINX_LIBRARY}" "${ROVIS_SPHINXBASE_LIBRARY}")
  target_compile_definitions(rovis_asr INTERFACE ROVIS_POCKETSPHINX_PREALPHA=1)
else()  # 5.x: one library, ps_config_t
  find_path(ROVIS_POCKETSPHINX_INCLUDE pocketsphinx.h HINTS ${ROVIS_ASR_INCLUDE_DIRS} REQUIRED)
  target_include_directories(rovis_asr INTERFACE "${ROVIS_POCKETSPHINX_INCLUDE}")
  target_link_libraries(rovis_asr INTERFACE "${ROVIS_POCKETSPHINX_LIBRARY}")
endif()
rovis_stage_library(speech SOURCES src/speech/sound.cpp src/speech/synthesis.cpp src/speech/features.cpp
  src/speech/dtw.cpp src/speech/align.cpp src/speech/labels.cpp src/speech/acoustic.cpp src/speech/landmarks.cpp src/speech/samples.cpp
  LINKS rovis::tracks PRIVATE_LINKS PkgConfig::ROVIS_AUDIO rovis_asr nlohmann_json::nlohmann_json)
set_source_files_properties(src/speech/acoustic.cpp PROPERTIES
  COMPILE_DEFINITIONS "ROVIS_ACOUSTIC_MODEL_DIR=\"${ROVIS_ACOUSTIC_MODEL_DIR}\"")
rovis_stage_library(io SOURCES src/io/json_export.cpp src/io/keys_document.cpp src/io/moho_export.cpp src/io/timing_export.cpp
  LINKS rovis::tracks rovis::phonology rovis::speech PRIVATE_LINKS nlohmann_json::nlohmann_json)

if(ROVIS_BUILD_CLI)
  add_executable(rovis_cli cli/main.cpp cli/batch.cpp cli/files.cpp cli/sound_commands.cpp)
  set_target_properties(rovis_cli PROPERTIES OUTPUT_NAME rovis)
  target_link_libraries(rovis_cli PRIVATE rovis::io nlohmann_json::nlohmann_json)
  # batch finds Blender's side (the add-on, scripts/batch_worker.py) in this checkout.
  target_compile_definitions(rovis_cli PRIVATE ROVIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rovis_set_warnings(rovis_cli)
endif()
