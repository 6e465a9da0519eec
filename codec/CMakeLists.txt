# codec: lossless and DCT coding; depends on color only.
add_library(imgtool_codec STATIC
  bit_io.cpp
  huffman.cpp
  rle.cpp
  predict.cpp
  deflate.cpp
  chain.cpp
  container.cpp
  sequence.cpp
)
target_link_libraries(imgtool_codec PUBLIC imgtool_color PRIVATE ZLIB::ZLIB)
