# Fails when a library folder includes a header of a folder it must not depend on:
# color includes nothing of codec/quantize/render/apps; codec, quantize and render include
# color/ only (never each other or apps/).
set(rules
  "color:codec|quantize|render|apps"
  "codec:quantize|render|apps"
  "quantize:codec|render|apps"
  "render:codec|quantize|apps")
set(violations "")
foreach(rule IN LISTS rules)
  string(REPLACE ":" ";" parts "${rule}")
  list(GET parts 0 folder)
  list(GET parts 1 forbidden)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${folder}/*.hpp" "${SOURCE_DIR}/${folder}/*.cpp"
       "${SOURCE_DIR}/${folder}/*.h")
  foreach(f IN LISTS files)
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<](${forbidden})/")
    foreach(l IN LISTS lines)
      string(APPEND violations "${f}: ${l}\n")
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "Forbidden cross-module includes:\n${violations}")
endif()
message(STATUS "include rules hold")
