# The test suite: GoogleTest executables per module, discovered by CTest, plus CLI end-to-end
# tests and an architecture check. Layout mirrors the source tree.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# imgtool_add_test(NAME SOURCES... [LIBS lib...]) — one gtest executable, tests discovered.
function(imgtool_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE imgtool_options GTest::gtest GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    IMGTOOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    IMGTOOL_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  add_dependencies(${name} imgtool_oiio)  # image files beyond PNG/PNM are read through it
  # The stress suite: tests named Suite.Stress* (adversarial inputs, each stating the bound it
  # checks) carry the CTest label `stress` (`ctest -L stress`); every other test is discovered
  # apart from them, so each runs once.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*.Stress*" TEST_LIST ${name}_plain
    PROPERTIES TIMEOUT 300 ENVIRONMENT "${IMGTOOL_TEST_ENVIRONMENT}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "*.Stress*" TEST_LIST ${name}_stress
    PROPERTIES TIMEOUT 300 LABELS stress ENVIRONMENT "${IMGTOOL_TEST_ENVIRONMENT}")
endfunction()

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)

# Sanitizer builds: known leaks inside OpenImageIO are suppressed (see lsan.supp), and thread-local
# storage is not scanned (use_tls=0: GCC 12's LeakSanitizer crashes reading a resized DTV, see
# lsan.supp); the test processes and the imgtool processes they start inherit this environment.
set(IMGTOOL_TEST_ENVIRONMENT "")
if(IMGTOOL_SANITIZE)
  set(IMGTOOL_TEST_ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0:use_tls=0")
endif()

add_subdirectory(color)
add_subdirectory(codec)
add_subdirectory(quantize)
add_subdirectory(render)
add_subdirectory(apps)
add_subdirectory(fuzz)
# The Python module's pytest suite (apps/python), when the module is built.
if(IMGTOOL_PYTHON)
  add_subdirectory(python)
endif()

# The folder rules of tests/architecture/check_includes.cmake: color/core below colour science,
# codec/jpeg and codec/lossless apart, detail/ headers private, only apps/ joins the libraries.
add_test(NAME architecture.include_rules
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.cmake)
# The check itself must be able to fail: on a tree with one violating file per rule, every file
# must be reported.
add_test(NAME architecture.include_rules_catch_violations
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/architecture/violating_tree
          -DEXPECT_ALL=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.cmake)
