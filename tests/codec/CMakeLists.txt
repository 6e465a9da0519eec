imgtool_add_test(codec_test bit_io_test.cpp huffman_test.cpp rle_test.cpp predict_test.cpp LIBS imgtool_codec)
