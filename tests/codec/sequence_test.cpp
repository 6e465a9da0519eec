// Frame sequences: lossless round trips, random access from keyframes, the open-loop drift and
// the closed-loop Q/2 bound on the shipped video frames, and hostile files.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "codec/lossless/container.hpp"
#include "codec/lossless/deflate.hpp"
#include "codec/lossless/sequence.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::codec {
namespace {

namespace fs = std::filesystem;

std::vector<Image> shipped_frames() {
    std::vector<std::string> paths;
    for (const auto& e : fs::directory_iterator(fs::path(IMGTOOL_SOURCE_DIR) / "data/sequence"))
        paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
    std::vector<Image> frames;
    for (const auto& p : paths) frames.push_back(std::move(read_image(p).value()));
    return frames;
}

std::vector<ConstImageView> views_of(const std::vector<Image>& frames) {
    std::vector<ConstImageView> v;
    for (const Image& f : frames) v.push_back(f.view());
    return v;
}

// A small synthetic clip: a bright square moving over a noisy background.
std::vector<Image> moving_square(int frames, int channels) {
    std::mt19937 rng(7);
    std::vector<Image> out;
    for (int t = 0; t < frames; ++t) {
        Image img = std::move(Image::create(23, 17, channels, SampleType::uint8).value());
        for (int y = 0; y < 17; ++y) {
            auto* row = img.row_as<std::uint8_t>(y);
            for (int x = 0; x < 23; ++x) {
                for (int c = 0; c < channels; ++c) {
                    const bool inside = x >= t && x < t + 6 && y >= 4 && y < 10;
                    row[x * channels + c] = inside ? 250 : std::uint8_t(20 + rng() % 40 + 10 * c);
                }
            }
        }
        out.push_back(std::move(img));
    }
    return out;
}

TEST(Sequence, LosslessRoundTripIsBitExact) {
    for (int channels : {1, 3, 4}) {
        auto frames = moving_square(9, channels);
        for (int interval : {1, 3, 8, 100}) {
            SequenceOptions o;
            o.keyframe_interval = interval;
            auto bytes = encode_sequence(views_of(frames), o);
            ASSERT_TRUE(bytes.ok()) << bytes.error().describe();
            auto back = decode_sequence(*bytes);
            ASSERT_TRUE(back.ok()) << back.error().describe();
            ASSERT_EQ(back->size(), frames.size());
            for (std::size_t i = 0; i < frames.size(); ++i)
                EXPECT_TRUE(same_pixels(frames[i].view(), (*back)[i].view())) << i;
        }
    }
}

// The context coder: keyframes by lossless-ctx, delta frames by its temporal mode. On a clip
// whose background does not change between frames, the temporal frames win; every frame and
// random access decode exactly; a delta frame without its reference is an error.
TEST(Sequence, ContextCoderRoundTripsAndUsesTemporalPrediction) {
    for (int channels : {1, 3}) {
        // A fixed noisy background (the same noise in every frame) and a moving square.
        std::vector<Image> frames;
        std::mt19937 rng(3);
        std::vector<std::uint8_t> noise(64 * 48 * std::size_t(channels));
        for (auto& v : noise) v = std::uint8_t(rng() % 200);
        for (int t = 0; t < 10; ++t) {
            Image img = std::move(Image::create(64, 48, channels, SampleType::uint8).value());
            for (int y = 0; y < 48; ++y) {
                auto* row = img.row_as<std::uint8_t>(y);
                for (int x = 0; x < 64; ++x) {
                    for (int c = 0; c < channels; ++c) {
                        const bool inside = x >= 3 * t && x < 3 * t + 9 && y >= 10 && y < 20;
                        row[x * channels + c] = inside ? 250 : noise[(std::size_t(y) * 64 + std::size_t(x)) * std::size_t(channels) + std::size_t(c)];
                    }
                }
            }
            frames.push_back(std::move(img));
        }
        SequenceOptions fast, ctx;
        ctx.coder = SequenceCoder::context;
        fast.keyframe_interval = ctx.keyframe_interval = 100;
        auto a = encode_sequence(views_of(frames), fast), b = encode_sequence(views_of(frames), ctx);
        ASSERT_TRUE(a && b) << (a ? b.error().describe() : a.error().describe());
        auto info = read_sequence_info(*b);
        ASSERT_TRUE(info);
        int deltas = 0;
        for (const FrameEntry& e : info->frames) deltas += !e.keyframe;
        EXPECT_GE(deltas, 8) << "temporal prediction should win on a static background";
        // Far below spatial coding (every frame a keyframe); on such exactly static content the
        // fast coder's RLE deltas stay smaller still (about 4.8 KB against 5.0 KB for grey): the
        // context coder has no temporal run mode.
        SequenceOptions spatial = ctx;
        spatial.keyframe_interval = 1;
        auto k = encode_sequence(views_of(frames), spatial);
        ASSERT_TRUE(k);
        EXPECT_LT(double(b->size()), 0.5 * double(k->size()));
        EXPECT_LT(double(b->size()), 1.2 * double(a->size()));
        auto back = decode_sequence(*b);
        ASSERT_TRUE(back) << back.error().describe();
        for (std::size_t i = 0; i < frames.size(); ++i) {
            EXPECT_TRUE(same_pixels(frames[i].view(), (*back)[i].view())) << i;
            auto one = decode_sequence_frame(*b, *info, int(i));
            ASSERT_TRUE(one);
            EXPECT_TRUE(same_pixels(frames[i].view(), one->view())) << i;
        }
    }
}

// On the shipped video, the context coder is smaller than the fast coder, and its temporal mode
// is chosen for some frames (measured: 2.911 against 2.925 bpp with every frame spatial).
TEST(Sequence, ContextCoderOnTheShippedVideo) {
    auto frames = shipped_frames();
    SequenceOptions fast, ctx;
    ctx.coder = SequenceCoder::context;
    fast.keyframe_interval = ctx.keyframe_interval = 16;
    auto a = encode_sequence(views_of(frames), fast), b = encode_sequence(views_of(frames), ctx);
    ASSERT_TRUE(a && b);
    EXPECT_LT(b->size(), a->size());
    auto info = read_sequence_info(*b);
    ASSERT_TRUE(info);
    std::uint64_t key_bytes = 0, all_bytes = 0;
    int deltas = 0;
    for (const FrameEntry& e : info->frames) deltas += !e.keyframe;
    EXPECT_GE(deltas, 1);
    (void)key_bytes, (void)all_bytes;
    auto back = decode_sequence(*b);
    ASSERT_TRUE(back);
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_TRUE(same_pixels(frames[i].view(), (*back)[i].view())) << i;
}

TEST(Sequence, RandomAccessEqualsSequentialDecoding) {
    auto frames = moving_square(11, 3);
    SequenceOptions o;
    o.keyframe_interval = 4;
    o.mode = TemporalMode::closed_loop;
    o.step = 6;
    auto bytes = encode_sequence(views_of(frames), o);
    ASSERT_TRUE(bytes.ok());
    auto info = read_sequence_info(*bytes);
    ASSERT_TRUE(info.ok());
    EXPECT_TRUE(info->frames[0].keyframe);
    EXPECT_TRUE(info->frames[4].keyframe);
    EXPECT_TRUE(info->frames[8].keyframe);
    EXPECT_FALSE(info->frames[5].keyframe);
    auto all = decode_sequence(*bytes);
    ASSERT_TRUE(all.ok());
    for (int i = 0; i < 11; ++i) {
        auto one = decode_sequence_frame(*bytes, *info, i);
        ASSERT_TRUE(one.ok());
        EXPECT_TRUE(same_pixels(one->view(), (*all)[std::size_t(i)].view())) << i;
    }
    EXPECT_FALSE(decode_sequence_frame(*bytes, *info, 11).ok());
}

// The course's warning, measured: open-loop errors add up between keyframes; closed-loop
// errors stay within Q/2 in every frame.
TEST(Sequence, OpenLoopDriftsAndClosedLoopIsBoundedOnTheShippedVideo) {
    auto frames = shipped_frames();
    ASSERT_EQ(frames.size(), 16u);
    const int q = 8;
    std::vector<double> open_err, closed_err;
    for (TemporalMode mode : {TemporalMode::open_loop, TemporalMode::closed_loop}) {
        SequenceOptions o;
        o.mode = mode;
        o.step = q;
        o.keyframe_interval = 16;
        auto bytes = encode_sequence(views_of(frames), o);
        ASSERT_TRUE(bytes.ok());
        auto back = decode_sequence(*bytes);
        ASSERT_TRUE(back.ok());
        for (std::size_t i = 0; i < frames.size(); ++i) {
            auto st = error_stats(frames[i].view(), (*back)[i].view());
            ASSERT_TRUE(st.ok());
            (mode == TemporalMode::open_loop ? open_err : closed_err).push_back(st->max_abs_error);
        }
    }
    EXPECT_EQ(open_err[0], 0);    // keyframe
    EXPECT_EQ(closed_err[0], 0);
    for (std::size_t i = 1; i < closed_err.size(); ++i) EXPECT_LE(closed_err[i], q / 2) << i;
    EXPECT_LE(open_err[1], q / 2);  // the first delta has nothing to inherit
    EXPECT_GT(open_err[15], 3 * (q / 2));  // measured: 37 after 15 deltas
    EXPECT_GT(open_err[15], open_err[3]);
    EXPECT_GT(open_err[8], open_err[2]);
}

TEST(Sequence, KeyframesResetOpenLoopDrift) {
    auto frames = shipped_frames();
    SequenceOptions o;
    o.mode = TemporalMode::open_loop;
    o.step = 8;
    o.keyframe_interval = 4;
    auto bytes = encode_sequence(views_of(frames), o);
    ASSERT_TRUE(bytes.ok());
    auto back = decode_sequence(*bytes);
    ASSERT_TRUE(back.ok());
    for (int i : {0, 4, 8, 12}) {
        EXPECT_TRUE(same_pixels(frames[std::size_t(i)].view(), (*back)[std::size_t(i)].view()))
            << i;
    }
}

TEST(Sequence, RejectsMismatchedAndNonByteFrames) {
    auto frames = moving_square(3, 3);
    frames.push_back(std::move(Image::create(5, 5, 3, SampleType::uint8).value()));
    auto r = encode_sequence(views_of(frames), {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::size_mismatch);
    std::vector<Image> floats;
    floats.push_back(std::move(Image::create(4, 4, 1, SampleType::float32).value()));
    EXPECT_EQ(encode_sequence(views_of(floats), {}).error().kind, ErrorKind::invalid_argument);
    EXPECT_FALSE(encode_sequence({}, {}).ok());
    SequenceOptions bad;
    bad.mode = TemporalMode::closed_loop;
    bad.step = 0;
    EXPECT_FALSE(encode_sequence(views_of(moving_square(2, 1)), bad).ok());
}

TEST(Sequence, HostileFilesGiveTypedErrors) {
    auto frames = moving_square(5, 1);
    SequenceOptions o;
    o.keyframe_interval = 2;
    auto bytes = encode_sequence(views_of(frames), o);
    ASSERT_TRUE(bytes.ok());
    for (std::size_t n = 0; n < bytes->size(); n += 7) {
        std::span<const std::uint8_t> cut(bytes->data(), n);
        auto r = decode_sequence(cut);
        ASSERT_FALSE(r.ok()) << n;
        EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data) << n;
    }
    std::mt19937 rng(3);
    for (int trial = 0; trial < 200; ++trial) {
        auto flipped = *bytes;
        flipped[rng() % flipped.size()] ^= std::uint8_t(1u << (rng() % 8));
        auto r = decode_sequence(flipped);
        EXPECT_FALSE(r.ok());  // the CRC catches every single-bit flip
    }
    // A single-image container is not a sequence and vice versa.
    EXPECT_FALSE(decode_container(*bytes).ok());
    EXPECT_TRUE(is_sequence(*bytes));
}

}  // namespace
}  // namespace imgtool::codec
