# libFuzzer targets (clang only; docs/reliability.md). The library itself is compiled with
# -fsanitize=fuzzer-no-link,address,undefined by the top-level CMakeLists when
# UNDERACT_BUILD_FUZZERS is on; each target adds the libFuzzer main.
foreach(t model scenario expression csv arrays mujoco_files)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE underact::underact yaml-cpp)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${UNDERACT_WARNINGS})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE UNDERACT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endforeach()
# the Python module's calls that take arrays, without Python (python/src/calls.cpp)
target_sources(fuzz_arrays PRIVATE ${PROJECT_SOURCE_DIR}/python/src/calls.cpp)
