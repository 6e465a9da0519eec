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
  dct.cpp
  dct_avx2.cpp
  jpeg_tables.cpp
  jpeg_huffman.cpp
  jpeg_color.cpp
  jpeg_trellis.cpp
  jpeg_encoder.cpp
  jpeg_progressive.cpp
  jpeg_scan.cpp
  jpeg_decoder.cpp
)
target_link_libraries(imgtool_codec PUBLIC imgtool_color PRIVATE ZLIB::ZLIB)
