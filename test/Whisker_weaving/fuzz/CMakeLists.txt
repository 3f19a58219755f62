# Reader fuzzing (doc/Whisker_weaving/sanitize.md). Included from the top
# level only with -DWHISKER_WEAVING_BUILD_FUZZ=ON (scripts/sanitize_check.sh),
# so the normal build never compiles it.
#
# fuzz_readers: the deterministic seeded mutator CI runs (any compiler; the
# sanitizer flags come from the configuration, e.g. CMAKE_CXX_FLAGS).
add_executable(fuzz_readers fuzz_readers.cpp)
target_link_libraries(fuzz_readers PRIVATE CGAL::Whisker_weaving)
set_target_properties(fuzz_readers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_bin)

# fuzz_readers_libfuzzer: the same checks as a libFuzzer target, for long
# local runs; only with clang (Debian: clang-14 libclang-rt-14-dev).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(fuzz_readers_libfuzzer fuzz_readers.cpp)
  target_link_libraries(fuzz_readers_libfuzzer PRIVATE CGAL::Whisker_weaving)
  target_compile_definitions(fuzz_readers_libfuzzer PRIVATE WW_LIBFUZZER=1)
  target_compile_options(fuzz_readers_libfuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_readers_libfuzzer PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_readers_libfuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_bin)
endif()
