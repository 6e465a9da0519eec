imgtool_add_test(codec_test bit_io_test.cpp huffman_test.cpp rle_test.cpp predict_test.cpp chain_test.cpp container_test.cpp sequence_test.cpp deflate_test.cpp dct_test.cpp LIBS imgtool_codec)
