add_executable(imgtool main.cpp)
target_link_libraries(imgtool PRIVATE imgtool_color)
