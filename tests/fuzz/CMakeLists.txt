# libFuzzer targets. scripts/fuzz configures a separate build with clang and the sanitizers in
# CMAKE_CXX_FLAGS (so that the core libraries are instrumented too) and runs them.
add_executable(phonemize_fuzzer phonemize_fuzzer.cpp)
target_link_libraries(phonemize_fuzzer PRIVATE rovis::io rovis::tracks)
add_executable(labels_fuzzer labels_fuzzer.cpp)
target_link_libraries(labels_fuzzer PRIVATE rovis::speech rovis::tracks)
add_executable(sound_fuzzer sound_fuzzer.cpp)
target_link_libraries(sound_fuzzer PRIVATE rovis::speech)
foreach(fuzzer phonemize_fuzzer labels_fuzzer sound_fuzzer)
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
