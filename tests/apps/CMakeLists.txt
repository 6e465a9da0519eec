# End-to-end tests of the built imgtool binary: exit codes, stdout, stderr and output files.
imgtool_add_test(cli_test cli_test.cpp LIBS imgtool_color nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE IMGTOOL_BINARY="$<TARGET_FILE:imgtool>")
add_dependencies(cli_test imgtool)
