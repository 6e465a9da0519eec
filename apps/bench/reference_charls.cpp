// JPEG-LS (ITU-T T.87, LOCO-I) by CharLS as a reference of `imgtool bench codec --lossless`:
// near-lossless 0 (exact), 8-bit grey without a colour transform, RGB with CharLS's HP1
// transform (an HP extension to T.87: R−G, G, B−G, signalled in an APP8 "mrfx" segment that the
// decoder reads and inverts). See reference_lossless.hpp.
#include "apps/bench/reference_lossless.hpp"

#if IMGTOOL_HAVE_CHARLS
#include <charls/charls.h>
#endif

namespace imgtool::bench {

#if IMGTOOL_HAVE_CHARLS

bool charls_available() { return true; }

CoderPair charls_coder(ConstImageView image, CharlsInterleave interleave) {
    auto encode = [interleave](ConstImageView in) -> Result<Bytes> {
        if (in.type() != SampleType::uint8 || (in.channels() != 1 && in.channels() != 3))
            return make_error(ErrorKind::invalid_argument, "CharLS reference: 8-bit grey or RGB only");
        if (in.width() < 1 || in.height() < 1 || in.width() > 65535 || in.height() > 65535)
            return make_error(ErrorKind::invalid_argument, "CharLS reference: JPEG-LS takes 1 to 65535 pixels a side");
        try {
            charls::jpegls_encoder encoder;
            encoder.frame_info({std::uint32_t(in.width()), std::uint32_t(in.height()), 8, in.channels()})
                .near_lossless(0);
            if (in.channels() == 3) {
                encoder
                    .interleave_mode(interleave == CharlsInterleave::sample ? charls::interleave_mode::sample
                                                                            : charls::interleave_mode::line)
                    .color_transformation(charls::color_transformation::hp1);
            }
            Bytes out(encoder.estimated_destination_size());
            encoder.destination(out.data(), out.size());
            // The bytes from the first row's start to the last row's end (rows may be padded).
            const std::size_t span = std::size_t(in.stride_bytes()) * std::size_t(in.height() - 1) + in.row_bytes();
            out.resize(encoder.encode(in.row(0), span, std::uint32_t(in.stride_bytes())));
            return out;
        } catch (const charls::jpegls_error& e) {
            return make_error(ErrorKind::invalid_argument, std::string("CharLS could not encode: ") + e.what());
        }
    };
    auto decode = [](const Bytes& bytes, Bytes& pixels) {
        try {
            charls::jpegls_decoder decoder;
            decoder.source(bytes.data(), bytes.size()).read_header();
            pixels.resize(decoder.destination_size());
            decoder.decode(pixels.data(), pixels.size());
            return true;
        } catch (const charls::jpegls_error&) {
            return false;
        }
    };
    return byte_coder(encode, into_buffer(decode, image, "CharLS could not decode its JPEG-LS stream"));
}

#else

bool charls_available() { return false; }

CoderPair charls_coder(ConstImageView image, CharlsInterleave) {
    return byte_coder(
        [](ConstImageView) -> Result<Bytes> {
            return make_error(ErrorKind::invalid_argument, "built without CharLS (libcharls-dev)");
        },
        into_buffer([](const Bytes&, Bytes&) { return false; }, image, "built without CharLS"));
}

#endif

}  // namespace imgtool::bench
