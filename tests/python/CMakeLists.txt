# The Python module's tests (pytest, Debian's python3-pytest for /usr/bin/python3): one CTest per
# file, run as `python3 -m pytest FILE` with the built module on PYTHONPATH and the built
# imgtool executable for the agreement tests. test_resources.py measures RSS and GIL release: RUN_SERIAL.
#
# Sanitizer builds: the module is linked with ASan/UBSan, whose runtime must come first in the
# process, so the interpreter (not built with it) gets it by LD_PRELOAD; leak detection is off
# there (CPython's own allocations at exit are not ours; test_resources.py checks leaks by RSS,
# with ASan's quarantine off so that freed memory does not count).
set(IMGTOOL_PYTEST_ENV
  "PYTHONPATH=${IMGTOOL_PYTHON_MODULE_DIR}"
  "IMGTOOL_EXE=$<TARGET_FILE:imgtool>"
  "IMGTOOL_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "MPLBACKEND=Agg"
  "PYTHONDONTWRITEBYTECODE=1")
if(IMGTOOL_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE IMGTOOL_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                  OUTPUT_VARIABLE IMGTOOL_LIBUBSAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND IMGTOOL_PYTEST_ENV "LD_PRELOAD=${IMGTOOL_LIBASAN}:${IMGTOOL_LIBUBSAN}"
       "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
       "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:use_tls=0")
endif()

foreach(name arrays errors cli_agreement stub resources examples)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${IMGTOOL_PYTEST_ENV}" TIMEOUT 900)
endforeach()
set_tests_properties(python.resources PROPERTIES RUN_SERIAL TRUE)
if(IMGTOOL_SANITIZE)
  # ASan keeps freed memory in its quarantine (256 MB by default), which the RSS bound of the
  # leak test would count; without it freed blocks are reused and the bound means what it says.
  set(IMGTOOL_PYTEST_RESOURCES_ENV ${IMGTOOL_PYTEST_ENV})
  list(TRANSFORM IMGTOOL_PYTEST_RESOURCES_ENV REPLACE "^ASAN_OPTIONS=.*$"
       "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:quarantine_size_mb=0")
  set_tests_properties(python.resources PROPERTIES ENVIRONMENT "${IMGTOOL_PYTEST_RESOURCES_ENV}")
endif()
