# codec: depends on color only. It has no sources yet (its issue adds them); the target exists so
# that apps/ and tests/ link against the final shape from the start.
add_library(imgtool_codec INTERFACE)
target_link_libraries(imgtool_codec INTERFACE imgtool_color)
