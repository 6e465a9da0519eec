imgtool_add_test(codec_test bit_io_test.cpp huffman_test.cpp huffman4_test.cpp rle_test.cpp predict_test.cpp chain_test.cpp context_coder_test.cpp context_paths_test.cpp container_test.cpp sequence_test.cpp deflate_test.cpp dct_test.cpp jpeg_test.cpp jpeg_rdo_test.cpp jpeg_progressive_test.cpp LIBS imgtool_codec)

# JPEG interoperability with libjpeg-turbo (TurboJPEG API, cjpeg/djpeg) and OpenImageIO.
if(TURBOJPEG_FOUND)
  imgtool_add_test(jpeg_interop_test jpeg_interop_test.cpp
    LIBS imgtool_codec imgtool_color PkgConfig::TURBOJPEG)
  # libjpeg's own API: arithmetic-coded files with non-default DAC conditioning (no cjpeg option).
  pkg_check_modules(LIBJPEG IMPORTED_TARGET libjpeg)
  if(LIBJPEG_FOUND)
    target_link_libraries(jpeg_interop_test PRIVATE PkgConfig::LIBJPEG)
    target_compile_definitions(jpeg_interop_test PRIVATE IMGTOOL_HAVE_LIBJPEG)
  endif()
endif()
