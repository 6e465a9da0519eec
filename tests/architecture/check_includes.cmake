# Fails when a source file includes a header of a folder it must not depend on. The rules:
#   color      includes nothing of codec/, quantize/, render/, apps/;
#   color/core (the image core) includes no colour science (color/<name>.hpp, outside core/);
#   codec, quantize, render include color/ only (never each other, never apps/);
#   codec/jpeg and codec/lossless never include each other (both may use codec/entropy);
#   codec/entropy includes neither of them;
#   render/ray (the ray tracer) and render/raster (the rasterizer) never include each other;
#   render/scene (what both share) includes neither;
#   a header in some folder's detail/ is private to that folder: only files under that folder
#   (and tests/) include it.
# Include paths are matched as written ("folder/.../name.hpp" from the repository root).
#
# -DSOURCE_DIR=DIR   the tree to check.
# -DEXPECT_ALL=ON    the self-test: every source file of DIR must break a rule (one file per rule
#                    in tests/architecture/violating_tree); succeeds only when all are reported.
cmake_policy(VERSION 3.25)
set(rules
  "color:(codec|quantize|render|apps)/"
  "color/core:color/[A-Za-z0-9_]+\\.h"
  "codec:(quantize|render|apps)/"
  "codec/jpeg:codec/lossless/"
  "codec/lossless:codec/jpeg/"
  "codec/entropy:codec/(jpeg|lossless)/"
  "quantize:(codec|render|apps)/"
  "render:(codec|quantize|apps)/"
  "render/ray:render/raster/"
  "render/raster:render/ray/"
  "render/scene:render/(ray|raster)/")

set(violations "")
set(offenders "")
function(report file line)
  set(violations "${violations}${file}: ${line}\n" PARENT_SCOPE)
  set(offenders ${offenders} "${file}" PARENT_SCOPE)
endfunction()

foreach(rule IN LISTS rules)
  string(FIND "${rule}" ":" colon)
  string(SUBSTRING "${rule}" 0 ${colon} folder)
  math(EXPR after "${colon} + 1")
  string(SUBSTRING "${rule}" ${after} -1 forbidden)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${folder}/*.hpp" "${SOURCE_DIR}/${folder}/*.cpp"
       "${SOURCE_DIR}/${folder}/*.h")
  foreach(f IN LISTS files)
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<](${forbidden})")
    foreach(l IN LISTS lines)
      report("${f}" "${l} (rule ${folder} must not include ${forbidden})")
    endforeach()
  endforeach()
endforeach()

# detail/ headers are private to the folder that holds the detail/ folder.
file(GLOB_RECURSE all_files "${SOURCE_DIR}/*.hpp" "${SOURCE_DIR}/*.cpp" "${SOURCE_DIR}/*.h")
foreach(f IN LISTS all_files)
  file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
  if(rel MATCHES "^(tests|build)/")
    continue()
  endif()
  file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<][A-Za-z0-9_/]+/detail/")
  foreach(l IN LISTS lines)
    string(REGEX REPLACE "^[^\"<]*[\"<]([A-Za-z0-9_/]+)/detail/.*$" "\\1" owner "${l}")
    string(LENGTH "${owner}/" n)
    string(SUBSTRING "${rel}" 0 ${n} prefix)
    if(NOT prefix STREQUAL "${owner}/")
      report("${f}" "${l} (private header of ${owner}/)")
    endif()
  endforeach()
endforeach()

if(EXPECT_ALL)
  set(missed "")
  foreach(f IN LISTS all_files)
    if(NOT f IN_LIST offenders)
      string(APPEND missed "  ${f}\n")
    endif()
  endforeach()
  if(missed)
    message(FATAL_ERROR "The include check let these violating files pass:\n${missed}")
  endif()
  list(LENGTH all_files n)
  message(STATUS "include check caught all ${n} violating files:\n${violations}")
  return()
endif()

if(violations)
  message(FATAL_ERROR "Forbidden includes:\n${violations}")
endif()
message(STATUS "include rules hold")
