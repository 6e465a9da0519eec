# codec: lossless and DCT coding; depends on color only.
add_library(imgtool_codec STATIC
  entropy/bit_io.cpp
  entropy/huffman.cpp
  entropy/huffman4.cpp
  entropy/checksum.cpp
  lossless/rle.cpp
  lossless/predict.cpp
  lossless/deflate.cpp
  lossless/chain.cpp
  lossless/container.cpp
  lossless/sequence.cpp
  lossless/context_planes.cpp
  lossless/context_coder.cpp
  lossless/context_encoder.cpp
  entropy/rans.cpp
  jpeg/dct.cpp
  jpeg/dct_avx2.cpp
  jpeg/jpeg_tables.cpp
  jpeg/jpeg_quant_sets.cpp
  jpeg/jpeg_huffman.cpp
  jpeg/jpeg_color.cpp
  jpeg/jpeg_trellis.cpp
  jpeg/jpeg_encoder.cpp
  jpeg/jpeg_symbols.cpp
  jpeg/jpeg_progressive_scans.cpp
  jpeg/jpeg_scan_script.cpp
  jpeg/jpeg_scan.cpp
  jpeg/jpeg_arith_scan.cpp
  jpeg/jpeg_output.cpp
  jpeg/jpeg_decoder.cpp
)
target_link_libraries(imgtool_codec PUBLIC imgtool_color PRIVATE ZLIB::ZLIB)
