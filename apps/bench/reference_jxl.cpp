// Lossless JPEG XL (modular mode) by libjxl as a reference of `imgtool bench codec --lossless`:
// JxlEncoderSetFrameLossless with uses_original_profile (no XYB), JXL_ENC_FRAME_SETTING_EFFORT
// as given (the bench runs 7, libjxl's default, and 3), no parallel runner (one thread), a bare
// codestream (no container boxes); decoded by JxlDecoder into the same interleaved 8-bit layout.
// See reference_lossless.hpp.
#include "apps/bench/reference_lossless.hpp"

#if IMGTOOL_HAVE_JXL
#include <jxl/decode.h>
#include <jxl/encode.h>

#include <memory>
#endif

namespace imgtool::bench {

#if IMGTOOL_HAVE_JXL

bool jxl_available() { return true; }

namespace {

struct EncoderDeleter {
    void operator()(JxlEncoder* e) const { JxlEncoderDestroy(e); }
};
struct DecoderDeleter {
    void operator()(JxlDecoder* d) const { JxlDecoderDestroy(d); }
};

JxlPixelFormat pixel_format(int channels) {
    return {std::uint32_t(channels), JXL_TYPE_UINT8, JXL_NATIVE_ENDIAN, 0};
}

Result<Bytes> jxl_encode(ConstImageView in, int effort) {
    auto failed = [](const char* what) {
        return make_error(ErrorKind::invalid_argument, std::string("libjxl: ") + what);
    };
    if (in.type() != SampleType::uint8 || (in.channels() != 1 && in.channels() != 3 && in.channels() != 4))
        return failed("8-bit grey, RGB or RGBA only");
    if (in.stride_bytes() != std::ptrdiff_t(in.row_bytes())) return failed("rows must be packed");
    std::unique_ptr<JxlEncoder, EncoderDeleter> enc(JxlEncoderCreate(nullptr));
    if (!enc) return failed("cannot create an encoder");
    JxlBasicInfo info;
    JxlEncoderInitBasicInfo(&info);
    info.xsize = std::uint32_t(in.width());
    info.ysize = std::uint32_t(in.height());
    info.bits_per_sample = 8;
    info.num_color_channels = in.channels() >= 3 ? 3 : 1;
    info.uses_original_profile = JXL_TRUE;  // required for lossless: no XYB
    if (in.channels() == 4) {
        info.num_extra_channels = 1;
        info.alpha_bits = 8;
    }
    if (JxlEncoderSetBasicInfo(enc.get(), &info) != JXL_ENC_SUCCESS) return failed("basic info refused");
    JxlColorEncoding color;
    JxlColorEncodingSetToSRGB(&color, in.channels() < 3 ? JXL_TRUE : JXL_FALSE);
    if (JxlEncoderSetColorEncoding(enc.get(), &color) != JXL_ENC_SUCCESS) return failed("colour encoding refused");
    JxlEncoderFrameSettings* settings = JxlEncoderFrameSettingsCreate(enc.get(), nullptr);
    if (!settings || JxlEncoderSetFrameLossless(settings, JXL_TRUE) != JXL_ENC_SUCCESS ||
        JxlEncoderFrameSettingsSetOption(settings, JXL_ENC_FRAME_SETTING_EFFORT, effort) != JXL_ENC_SUCCESS)
        return failed("lossless frame settings refused");
    const JxlPixelFormat format = pixel_format(in.channels());
    if (JxlEncoderAddImageFrame(settings, &format, in.row(0), in.row_bytes() * std::size_t(in.height())) !=
        JXL_ENC_SUCCESS)
        return failed("frame refused");
    JxlEncoderCloseInput(enc.get());
    Bytes out(in.row_bytes() * std::size_t(in.height()) / 4 + 4096);
    std::size_t used = 0;
    for (;;) {
        std::uint8_t* next = out.data() + used;
        std::size_t avail = out.size() - used;
        const JxlEncoderStatus st = JxlEncoderProcessOutput(enc.get(), &next, &avail);
        used = std::size_t(next - out.data());
        if (st == JXL_ENC_SUCCESS) break;
        if (st != JXL_ENC_NEED_MORE_OUTPUT) return failed("encoding failed");
        out.resize(out.size() * 2);
    }
    out.resize(used);
    return out;
}

bool jxl_decode(const Bytes& bytes, int channels, Bytes& pixels) {
    std::unique_ptr<JxlDecoder, DecoderDeleter> dec(JxlDecoderCreate(nullptr));
    if (!dec || JxlDecoderSubscribeEvents(dec.get(), JXL_DEC_BASIC_INFO | JXL_DEC_FULL_IMAGE) != JXL_DEC_SUCCESS)
        return false;
    if (JxlDecoderSetInput(dec.get(), bytes.data(), bytes.size()) != JXL_DEC_SUCCESS) return false;
    JxlDecoderCloseInput(dec.get());
    const JxlPixelFormat format = pixel_format(channels);
    for (;;) {
        switch (JxlDecoderProcessInput(dec.get())) {
            case JXL_DEC_BASIC_INFO:
                break;
            case JXL_DEC_NEED_IMAGE_OUT_BUFFER: {
                std::size_t size = 0;
                if (JxlDecoderImageOutBufferSize(dec.get(), &format, &size) != JXL_DEC_SUCCESS) return false;
                pixels.resize(size);
                if (JxlDecoderSetImageOutBuffer(dec.get(), &format, pixels.data(), size) != JXL_DEC_SUCCESS)
                    return false;
                break;
            }
            case JXL_DEC_FULL_IMAGE:
                break;  // one frame: the next call says SUCCESS
            case JXL_DEC_SUCCESS:
                return true;
            default:
                return false;
        }
    }
}

}  // namespace

CoderPair jxl_coder(ConstImageView image, int effort) {
    const int channels = image.channels();
    return byte_coder([effort](ConstImageView in) { return jxl_encode(in, effort); },
                      into_buffer([channels](const Bytes& b, Bytes& p) { return jxl_decode(b, channels, p); }, image,
                                  "libjxl could not decode its codestream"));
}

#else

bool jxl_available() { return false; }

CoderPair jxl_coder(ConstImageView image, int) {
    return byte_coder(
        [](ConstImageView) -> Result<Bytes> {
            return make_error(ErrorKind::invalid_argument, "built without libjxl (libjxl-dev)");
        },
        into_buffer([](const Bytes&, Bytes&) { return false; }, image, "built without libjxl"));
}

#endif

}  // namespace imgtool::bench
