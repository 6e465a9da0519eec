// FFV1 by libavcodec, the reference row of `imgtool bench seq` (see reference_ffv1.hpp).
//
// The options, set on the encoder and why:
//   level 3 (avctx->level)   FFV1 version 3 (RFC 9043), the current one: per-slice headers,
//                            the configuration record in extradata, slice CRCs.
//   coder "range_def"        the range coder with the default state-transition table. (In
//                            FFmpeg 5.1 coder=1 is the deprecated alias "ac" of "range_tab", a
//                            table tuned per stream in a first pass; the default table is
//                            "range_def", -2.) Measured once on data/sequence (2026-12-22, the
//                            same run otherwise): range_def 2.867 bpp, range_tab (coder=1) 2.821,
//                            Golomb-Rice (coder 0) 2.849 and 1.4x / 1.7x faster to encode /
//                            decode; the
//                            row keeps the default table the issue asked for.
//   context 1                the large context model (more contexts per plane): smaller output on
//                            photographs and renders, as the ffv1 documentation recommends for
//                            archival.
//   slices 1                 the minimum: one slice per frame, so that the contexts see the whole
//                            frame (more slices are for threads; we run one).
//   thread_count 1           one thread, like every coder of the bench.
//   slicecrc                 left at libavcodec's default (on for version 3: 4 bytes per slice),
//                            as our container carries a CRC-32 too.
//   gop_size                 the sequence codec's keyframe interval: FFV1 is intra-only, but its
//                            context states carry over from frame to frame inside a GOP and are
//                            reset at each keyframe.
// encode() = a fresh encoder context, each frame copied into an AVFrame, sent, its packet kept,
// then the flush; decode() = a fresh decoder context (the extradata), each packet decoded and its
// plane copied into one packed buffer of all frames. Context set-up is inside the timed runs for
// both (it is what a caller pays per sequence); bytes = all packets plus the extradata.
#include "apps/bench/reference_ffv1.hpp"

#include <memory>

#if IMGTOOL_HAVE_AVCODEC
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
#include <libavutil/mem.h>
#include <libavutil/opt.h>
}
#include <cstring>
#endif

namespace imgtool::bench {

#if IMGTOOL_HAVE_AVCODEC

bool ffv1_available() { return avcodec_find_encoder(AV_CODEC_ID_FFV1) && avcodec_find_decoder(AV_CODEC_ID_FFV1); }

namespace {

struct ContextDeleter {
    void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
    void operator()(AVPacket* p) const { av_packet_free(&p); }
};
using ContextPtr = std::unique_ptr<AVCodecContext, ContextDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;

Error av_failure(const std::string& what, int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return make_error(ErrorKind::invalid_argument, "FFV1 (libavcodec): " + what + ": " + text);
}

// What encode() produced and decode() rebuilt.
struct Ffv1State {
    int width = 0, height = 0;
    ColorSpace color_space{};
    Bytes extradata;
    Bytes packets;                       // all packets, back to back, then zero padding
    std::vector<std::size_t> packet_sizes;
    Bytes pixels;                        // decoded frames, packed, one after the other
    std::size_t coded_bytes() const {
        std::size_t n = extradata.size();
        for (std::size_t s : packet_sizes) n += s;
        return n;
    }
};

// Moves every packet the encoder has ready into `state`.
int drain_packets(AVCodecContext* enc, AVPacket* pkt, Ffv1State& state) {
    for (;;) {
        const int r = avcodec_receive_packet(enc, pkt);
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return 0;
        if (r < 0) return r;
        state.packets.insert(state.packets.end(), pkt->data, pkt->data + pkt->size);
        state.packet_sizes.push_back(std::size_t(pkt->size));
        av_packet_unref(pkt);
    }
}

Status ffv1_encode(std::span<const ConstImageView> frames, int gop_frames, Ffv1State& state) {
    const ConstImageView& first = frames[0];
    for (const ConstImageView& f : frames) {
        if (f.type() != SampleType::uint8 || f.channels() != 1)
            return make_error(ErrorKind::invalid_argument, "FFV1 reference: 8-bit grey frames only");
        if (f.width() != first.width() || f.height() != first.height())
            return make_error(ErrorKind::size_mismatch, "FFV1 reference: frames differ in size");
    }
    const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_FFV1);
    if (!codec) return make_error(ErrorKind::invalid_argument, "libavcodec has no FFV1 encoder");
    ContextPtr enc(avcodec_alloc_context3(codec));
    if (!enc) return make_error(ErrorKind::invalid_argument, "FFV1: cannot allocate the encoder");
    enc->width = first.width();
    enc->height = first.height();
    enc->pix_fmt = AV_PIX_FMT_GRAY8;
    enc->time_base = {1, 25};
    enc->thread_count = 1;
    enc->level = 3;
    enc->slices = 1;
    enc->gop_size = gop_frames;
    if (int r = av_opt_set(enc->priv_data, "coder", "range_def", 0); r < 0) return av_failure("option coder", r);
    if (int r = av_opt_set_int(enc->priv_data, "context", 1, 0); r < 0) return av_failure("option context", r);
    if (int r = avcodec_open2(enc.get(), codec, nullptr); r < 0) return av_failure("cannot open the encoder", r);

    state = Ffv1State{};
    state.width = first.width();
    state.height = first.height();
    state.color_space = first.color_space();
    if (enc->extradata && enc->extradata_size > 0)
        state.extradata.assign(enc->extradata, enc->extradata + enc->extradata_size);
    FramePtr frame(av_frame_alloc());
    PacketPtr pkt(av_packet_alloc());
    if (!frame || !pkt) return make_error(ErrorKind::invalid_argument, "FFV1: cannot allocate a frame");
    frame->format = AV_PIX_FMT_GRAY8;
    frame->width = first.width();
    frame->height = first.height();
    if (int r = av_frame_get_buffer(frame.get(), 0); r < 0) return av_failure("frame buffer", r);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        if (int r = av_frame_make_writable(frame.get()); r < 0) return av_failure("frame buffer", r);
        for (int y = 0; y < first.height(); ++y)
            std::memcpy(frame->data[0] + std::ptrdiff_t(y) * frame->linesize[0], frames[i].row(y),
                        frames[i].row_bytes());
        frame->pts = std::int64_t(i);
        if (int r = avcodec_send_frame(enc.get(), frame.get()); r < 0) return av_failure("encoding", r);
        if (int r = drain_packets(enc.get(), pkt.get(), state); r < 0) return av_failure("encoding", r);
    }
    if (int r = avcodec_send_frame(enc.get(), nullptr); r < 0) return av_failure("flushing", r);
    if (int r = drain_packets(enc.get(), pkt.get(), state); r < 0) return av_failure("flushing", r);
    state.packets.resize(state.packets.size() + AV_INPUT_BUFFER_PADDING_SIZE, 0);  // the decoder reads ahead
    return {};
}

Status ffv1_decode(Ffv1State& state) {
    const AVCodec* codec = avcodec_find_decoder(AV_CODEC_ID_FFV1);
    if (!codec) return make_error(ErrorKind::invalid_argument, "libavcodec has no FFV1 decoder");
    ContextPtr dec(avcodec_alloc_context3(codec));
    if (!dec) return make_error(ErrorKind::invalid_argument, "FFV1: cannot allocate the decoder");
    dec->thread_count = 1;
    dec->width = state.width;
    dec->height = state.height;
    if (!state.extradata.empty()) {
        dec->extradata = static_cast<std::uint8_t*>(av_mallocz(state.extradata.size() + AV_INPUT_BUFFER_PADDING_SIZE));
        if (!dec->extradata) return make_error(ErrorKind::invalid_argument, "FFV1: out of memory");
        std::memcpy(dec->extradata, state.extradata.data(), state.extradata.size());
        dec->extradata_size = int(state.extradata.size());
    }
    if (int r = avcodec_open2(dec.get(), codec, nullptr); r < 0) return av_failure("cannot open the decoder", r);
    FramePtr frame(av_frame_alloc());
    PacketPtr pkt(av_packet_alloc());
    if (!frame || !pkt) return make_error(ErrorKind::invalid_argument, "FFV1: cannot allocate a frame");
    const std::size_t frame_bytes = std::size_t(state.width) * std::size_t(state.height);
    state.pixels.resize(frame_bytes * state.packet_sizes.size());
    std::size_t decoded = 0, offset = 0;
    auto receive = [&]() -> int {
        for (;;) {
            const int r = avcodec_receive_frame(dec.get(), frame.get());
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return 0;
            if (r < 0) return r;
            if (decoded == state.packet_sizes.size() || frame->width != state.width ||
                frame->height != state.height || frame->format != AV_PIX_FMT_GRAY8)
                return AVERROR_INVALIDDATA;
            std::uint8_t* out = state.pixels.data() + decoded * frame_bytes;
            for (int y = 0; y < state.height; ++y)
                std::memcpy(out + std::size_t(y) * std::size_t(state.width),
                            frame->data[0] + std::ptrdiff_t(y) * frame->linesize[0], std::size_t(state.width));
            ++decoded;
            av_frame_unref(frame.get());
        }
    };
    for (std::size_t size : state.packet_sizes) {
        pkt->data = state.packets.data() + offset;  // not reference-counted: libavcodec copies it
        pkt->size = int(size);
        offset += size;
        if (int r = avcodec_send_packet(dec.get(), pkt.get()); r < 0) return av_failure("decoding", r);
        if (int r = receive(); r < 0) return av_failure("decoding", r);
    }
    if (int r = avcodec_send_packet(dec.get(), nullptr); r < 0) return av_failure("flushing the decoder", r);
    if (int r = receive(); r < 0) return av_failure("flushing the decoder", r);
    if (decoded != state.packet_sizes.size())
        return make_error(ErrorKind::corrupt_data, "FFV1 decoded " + std::to_string(decoded) + " frames of " +
                                                       std::to_string(state.packet_sizes.size()));
    return {};
}

}  // namespace

CoderPair ffv1_coder(int gop_frames) {
    auto state = std::make_shared<Ffv1State>();
    CoderPair c;
    c.encode = [state, gop_frames](std::span<const ConstImageView> frames) -> Result<std::size_t> {
        if (frames.empty()) return make_error(ErrorKind::invalid_argument, "FFV1: no frames");
        if (Status st = ffv1_encode(frames, gop_frames, *state); !st) return st.error();
        return state->coded_bytes();
    };
    c.decode = [state]() -> Result<std::vector<ConstImageView>> {
        if (Status st = ffv1_decode(*state); !st) return st.error();
        std::vector<ConstImageView> views;
        const std::size_t frame_bytes = std::size_t(state->width) * std::size_t(state->height);
        for (std::size_t i = 0; i < state->packet_sizes.size(); ++i)
            views.emplace_back(reinterpret_cast<const std::byte*>(state->pixels.data() + i * frame_bytes), state->width,
                               state->height, 1, SampleType::uint8, std::ptrdiff_t(state->width), state->color_space);
        return views;
    };
    return c;
}

#else

bool ffv1_available() { return false; }

CoderPair ffv1_coder(int) {
    CoderPair c;
    c.encode = [](std::span<const ConstImageView>) -> Result<std::size_t> {
        return make_error(ErrorKind::invalid_argument, "built without libavcodec (libavcodec-dev)");
    };
    c.decode = []() -> Result<std::vector<ConstImageView>> {
        return make_error(ErrorKind::invalid_argument, "built without libavcodec");
    };
    return c;
}

#endif

}  // namespace imgtool::bench
