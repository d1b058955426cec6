# libFuzzer targets. scripts/fuzz configures a separate build with clang and the sanitizers in
# CMAKE_CXX_FLAGS (so that the core libraries are instrumented too) and runs them.
add_executable(phonemize_fuzzer phonemize_fuzzer.cpp)
target_link_libraries(phonemize_fuzzer PRIVATE rovis::io rovis::tracks)
target_link_options(phonemize_fuzzer PRIVATE -fsanitize=fuzzer)
