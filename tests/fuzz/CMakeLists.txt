# Fuzzing: one libFuzzer harness per decoder (fuzz_<target>.cpp, each defining
# LLVMFuzzerTestOneInput), seed corpora made by make_corpus (corpus/<target>/), and crash inputs
# kept forever (regressions/<target>/).
#
# Every build (any compiler, also the asan preset): fuzz_<target>_replay links a harness with
# replay_main.cpp and CTest runs it on corpus/<target> and regressions/<target>
# (fuzz.<target>.replay), so every seed and every input that ever crashed a decoder is decoded
# on each test run.
# With -DIMGTOOL_FUZZ=ON (clang only; the `fuzz` preset, scripts/fuzz.sh): also the real fuzzers
# fuzz_<target>, linked with -fsanitize=fuzzer; the whole project is then compiled with coverage
# instrumentation, ASan and UBSan (-fsanitize=fuzzer-no-link,address,undefined).
set(IMGTOOL_FUZZ_TARGETS container sequence huffman rle diff ctx deflate jpeg scene image_io pnm_png)

option(IMGTOOL_FUZZ "Build the libFuzzer targets fuzz_<target> (needs clang)" OFF)
if(IMGTOOL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR
      "IMGTOOL_FUZZ=ON needs clang with libFuzzer, but CMAKE_CXX_COMPILER is "
      "${CMAKE_CXX_COMPILER} (${CMAKE_CXX_COMPILER_ID}). Use the preset: `cmake --preset fuzz` "
      "(clang++/clang, build/fuzz), or pass -DCMAKE_CXX_COMPILER=clang++ "
      "-DCMAKE_C_COMPILER=clang in a fresh build directory.")
  endif()
  # Coverage feedback and sanitizers for all of imgtool's code (OIIO and the other system
  # libraries stay uninstrumented); UBSan findings abort so libFuzzer records them.
  target_compile_options(imgtool_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  target_link_options(imgtool_options INTERFACE -fsanitize=address,undefined)
  if(NOT IMGTOOL_TEST_ENVIRONMENT)
    set(IMGTOOL_TEST_ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
  endif()
endif()

foreach(target IN LISTS IMGTOOL_FUZZ_TARGETS)
  add_executable(fuzz_${target}_replay fuzz_${target}.cpp replay_main.cpp)
  target_link_libraries(fuzz_${target}_replay PRIVATE imgtool_options imgtool_codec imgtool_render imgtool_color)
  target_include_directories(fuzz_${target}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(fuzz_${target}_replay imgtool_oiio)
  add_test(NAME fuzz.${target}.replay
    COMMAND fuzz_${target}_replay corpus/${target} regressions/${target}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(fuzz.${target}.replay PROPERTIES
    TIMEOUT 300 LABELS fuzz ENVIRONMENT "${IMGTOOL_TEST_ENVIRONMENT}")

  if(IMGTOOL_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE imgtool_options imgtool_codec imgtool_render imgtool_color)
    target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_${target} imgtool_oiio)
  endif()
endforeach()

# The seed generator; `make_corpus tests/fuzz/corpus` rewrites the committed seeds. The test
# only proves it still runs against the current encoders (into the build tree).
add_executable(make_corpus make_corpus.cpp)
target_link_libraries(make_corpus PRIVATE imgtool_options imgtool_codec imgtool_color)
add_test(NAME fuzz.make_corpus
  COMMAND make_corpus ${CMAKE_BINARY_DIR}/test-tmp/fuzz-corpus)
set_tests_properties(fuzz.make_corpus PROPERTIES
  TIMEOUT 120 LABELS fuzz ENVIRONMENT "${IMGTOOL_TEST_ENVIRONMENT}")
