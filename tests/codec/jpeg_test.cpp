// The JPEG codec on its own: tables, Huffman coding, encoder/decoder round trips, restart
// intervals, optimized tables, determinism and hostile input. Interoperability with
// libjpeg-turbo is in jpeg_interop_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <numeric>
#include <optional>
#include <random>

#include "codec/jpeg/detail/jpeg_bit_sink.hpp"
#include "codec/jpeg/detail/jpeg_block_mask.hpp"
#include "codec/jpeg/detail/jpeg_color.hpp"
#include "codec/jpeg/jpeg_decoder.hpp"
#include "codec/jpeg/jpeg_encoder.hpp"
#include "codec/jpeg/detail/jpeg_huffman.hpp"
#include "codec/jpeg/jpeg_tables.hpp"
#include "jpeg_test_util.hpp"

namespace imgtool::codec {
namespace {

using jpegtest::make_test_image;
using jpegtest::max_abs_diff;
using jpegtest::Pattern;

using jpegtest::decode;
using jpegtest::encode;

// Threads change nothing: the encoder's bytes (colour/DCT stage by block rows, entropy coding by
// restart interval) and the decoder's pixels (intervals decoded in parallel, output in bands)
// are the same for 1, 2 and 3 threads, for sequential and progressive files, grey and colour,
// every subsampling and odd sizes; a decoder object reused across files gives the same too.
TEST(JpegThreadsTest, SameBytesAndPixelsForEveryThreadCount) {
    JpegDecoder reused;
    Image kept;
    for (int channels : {1, 3}) {
        for (auto sub : {JpegSubsampling::s444, JpegSubsampling::s422, JpegSubsampling::s420}) {
            for (int restart : {0, 1, 7, 40}) {
                for (bool progressive : {false, true}) {
                    const Image img = make_test_image(203, 117, channels, Pattern::noise, 3);
                    JpegEncodeOptions o;
                    o.subsampling = sub;
                    o.restart_interval = restart;
                    o.progressive = progressive;
                    o.threads = 1;
                    const auto one = encode(img, o);
                    JpegDecodeOptions d;
                    d.threads = 1;
                    const Image ref = decode(one, d);
                    for (int t : {2, 3}) {
                        o.threads = t;
                        ASSERT_EQ(encode(img, o), one) << "threads " << t << " restart " << restart;
                        d.threads = t;
                        ASSERT_EQ(max_abs_diff(decode(one, d).view(), ref.view()), 0) << t;
                    }
                    ASSERT_TRUE(reused.decode(one, kept).ok());
                    ASSERT_EQ(max_abs_diff(kept.view(), ref.view()), 0);
                }
            }
        }
    }
}

// The per-stage times of the streaming passes: filled (every stage of a colour 4:2:0 file takes
// time), and asking for them changes neither the bytes nor the pixels.
TEST(JpegThreadsTest, StageTimesAreFilledAndChangeNothing) {
    const Image img = make_test_image(320, 200, 3, Pattern::noise, 9);
    JpegEncodeOptions o;
    const auto plain = encode(img, o);
    JpegEncodeStageTimes et;
    o.stage_times = &et;
    EXPECT_EQ(encode(img, o), plain);
    EXPECT_GT(et.color_s, 0);
    EXPECT_GT(et.downsample_s, 0);
    EXPECT_GT(et.dct_s, 0);
    EXPECT_GT(et.entropy_s, 0);
    JpegDecodeStageTimes dt;
    JpegDecodeOptions d;
    d.stage_times = &dt;
    EXPECT_EQ(max_abs_diff(decode(plain, d).view(), decode(plain).view()), 0);
    EXPECT_GT(dt.entropy_s, 0);
    EXPECT_GT(dt.idct_s, 0);
    EXPECT_GT(dt.output_s, 0);
}

// Restart markers are checked (E.1.4): an out-of-sequence or missing RSTm is a corrupt-data
// error with the marker's offset, with 1 and with 2 threads, never a crash or a partial image.
TEST(JpegThreadsTest, DamagedOrMissingRestartMarkersAreCorruptData) {
    const Image img = make_test_image(160, 96, 3, Pattern::noise, 5);
    JpegEncodeOptions o;
    o.restart_interval = 2;
    const auto good = encode(img, o);
    std::vector<std::size_t> rst;
    for (std::size_t i = 0; i + 1 < good.size(); ++i) {
        if (good[i] == 0xFF && good[i + 1] >= 0xD0 && good[i + 1] <= 0xD7) rst.push_back(i);
    }
    ASSERT_GT(rst.size(), 4u);
    auto renumbered = good;
    renumbered[rst[2] + 1] = static_cast<std::uint8_t>(0xD0 + ((renumbered[rst[2] + 1] - 0xD0 + 3) & 7));
    auto removed = good;
    removed.erase(removed.begin() + std::ptrdiff_t(rst[3]), removed.begin() + std::ptrdiff_t(rst[3] + 2));
    for (int t : {1, 2}) {
        JpegDecodeOptions d;
        d.threads = t;
        ASSERT_TRUE(decode_jpeg(good, d).ok());
        auto a = decode_jpeg(renumbered, d);
        ASSERT_FALSE(a.ok());
        EXPECT_EQ(a.error().kind, ErrorKind::corrupt_data);
        EXPECT_NE(a.error().message.find("out of sequence"), std::string::npos) << a.error().message;
        EXPECT_EQ(a.error().offset, rst[2]);
        auto b = decode_jpeg(removed, d);
        ASSERT_FALSE(b.ok());
        EXPECT_EQ(b.error().kind, ErrorKind::corrupt_data);
    }
}

TEST(JpegTablesTest, IjgQualityScaling) {
    EXPECT_EQ(jpeg::scaled_quant_table(jpeg::kLumaQuant, 50), jpeg::kLumaQuant);
    const auto q75 = jpeg::scaled_quant_table(jpeg::kLumaQuant, 75);
    EXPECT_EQ(q75[0], 8);   // (16·50 + 50) / 100
    EXPECT_EQ(q75[63], 50);  // (99·50 + 50) / 100
    for (auto v : jpeg::scaled_quant_table(jpeg::kChromaQuant, 100)) EXPECT_EQ(v, 1);
    for (auto v : jpeg::scaled_quant_table(jpeg::kChromaQuant, 1)) EXPECT_EQ(v, 255);
    EXPECT_EQ(jpeg::quality_scale(10), 500);
}

TEST(JpegTablesTest, UserTablesInCjpegFormat) {
    // One table: used for both; comments, commas and line breaks are allowed.
    std::string one = "# flat table\n";
    for (int i = 0; i < 64; ++i) one += std::to_string(i + 1) + (i % 8 == 7 ? "\n" : ", ");
    auto t = jpeg::parse_quant_tables(one);
    ASSERT_TRUE(t.ok()) << t.error().message;
    EXPECT_EQ((*t)[0][0], 1);
    EXPECT_EQ((*t)[0][63], 64);
    EXPECT_EQ((*t)[1], (*t)[0]);
    std::string two = one + one;
    two.replace(two.rfind("64"), 2, "99");
    auto t2 = jpeg::parse_quant_tables(two);
    ASSERT_TRUE(t2.ok());
    EXPECT_EQ((*t2)[1][63], 99);
    EXPECT_EQ((*t2)[0][63], 64);
    // Refusals: wrong count, zero, too large, garbage; the message names the line.
    EXPECT_FALSE(jpeg::parse_quant_tables("1 2 3").ok());
    EXPECT_FALSE(jpeg::parse_quant_tables(one + "5").ok());
    std::string zero = one;
    zero.replace(zero.find("1, "), 1, "0");
    EXPECT_FALSE(jpeg::parse_quant_tables(zero).ok());
    EXPECT_FALSE(jpeg::parse_quant_tables("40000 " + one.substr(one.find('\n') + 1)).ok());
    auto bad = jpeg::parse_quant_tables("# x\n1 2 x");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("line 2"), std::string::npos) << bad.error().message;
}

TEST(JpegCodecTest, AnnexKAsUserTablesGivesTheSameFile) {
    const Image img = make_test_image(48, 40, 3, Pattern::noise);
    JpegEncodeOptions o;
    o.quality = 75;
    auto standard = encode_jpeg(img.view(), o);
    o.base_tables = std::array<std::array<std::uint16_t, 64>, 2>{jpeg::kLumaQuant, jpeg::kChromaQuant};
    auto user = encode_jpeg(img.view(), o);
    ASSERT_TRUE(standard.ok() && user.ok());
    EXPECT_EQ(*standard, *user);
    // Coarser user tables give a smaller file.
    std::array<std::uint16_t, 64> coarse{};
    coarse.fill(60);
    o.base_tables = std::array<std::array<std::uint16_t, 64>, 2>{coarse, coarse};
    auto small = encode_jpeg(img.view(), o);
    ASSERT_TRUE(small.ok());
    EXPECT_LT(small->size(), standard->size());
}

TEST(JpegTablesTest, ZigzagIsAPermutation) {
    std::vector<int> seen(64, 0);
    for (auto z : jpeg::kZigzag) ++seen[z];
    for (int s : seen) EXPECT_EQ(s, 1);
    EXPECT_EQ(jpeg::kZigzag[2], 8);
    EXPECT_EQ(jpeg::kZigzag[63], 63);
}

TEST(JpegHuffmanTest, OptimalTableIsValidShorterAndAvoidsAllOnes) {
    std::mt19937 gen(5);
    for (int trial = 0; trial < 50; ++trial) {
        std::array<std::uint64_t, 256> counts{};
        const int used = 1 + int(gen() % 256);
        for (int i = 0; i < used; ++i) counts[gen() % 256] += 1 + (gen() % 4 == 0 ? gen() % 100000 : gen() % 10);
        const jpeg::HuffmanTable t = jpeg::optimal_table(counts);
        ASSERT_TRUE(t.validate().ok());
        auto enc = jpeg::make_encode_table(t);
        ASSERT_TRUE(enc.ok());
        for (int s = 0; s < 256; ++s) {
            if (counts[s] == 0) continue;
            const int len = enc->length[s];
            ASSERT_GE(len, 1);
            ASSERT_LE(len, 16);
            EXPECT_NE(enc->code[s], (1u << len) - 1) << "all-ones code";
        }
    }
}

TEST(JpegHuffmanTest, DecoderReadsWhatTheEncoderTableWrites) {
    const auto table = jpeg::HuffmanTable::from_spec(jpeg::standard_ac_luma());
    auto enc = jpeg::make_encode_table(table);
    auto dec = jpeg::HuffmanDecodeTable::build(table);
    ASSERT_TRUE(enc.ok() && dec.ok());
    BitWriter w;
    for (std::uint8_t s : table.values) w.put(enc->code[s], enc->length[s]);
    const auto bytes = w.finish();
    BitReader r(bytes);
    for (std::uint8_t s : table.values) EXPECT_EQ(dec->decode(r), s);
}

TEST(JpegHuffmanTest, OverSubscribedTableIsRefused) {
    jpeg::HuffmanTable t;
    t.bits[0] = 3;  // three 1-bit codes
    t.values = {0, 1, 2};
    EXPECT_FALSE(jpeg::HuffmanDecodeTable::build(t).ok());
    EXPECT_FALSE(jpeg::make_encode_table(t).ok());
}

struct RoundTripCase {
    int w, h, channels;
    JpegSubsampling sub;
    Pattern pattern;
    double min_psnr;
};

TEST(JpegCodecTest, RoundTripKeepsShapeAndQuality) {
    const RoundTripCase cases[] = {
        {64, 48, 3, JpegSubsampling::s444, Pattern::gradient, 40},
        {64, 48, 3, JpegSubsampling::s422, Pattern::gradient, 38},
        {64, 48, 3, JpegSubsampling::s420, Pattern::gradient, 38},
        {1, 1, 3, JpegSubsampling::s420, Pattern::flat, 45},
        {7, 9, 3, JpegSubsampling::s420, Pattern::gradient, 35},
        {2049, 3, 3, JpegSubsampling::s422, Pattern::gradient, 35},
        {33, 17, 1, JpegSubsampling::s420, Pattern::gradient, 40},
        {40, 24, 3, JpegSubsampling::s444, Pattern::flat, 45},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h) + "x" + std::to_string(c.channels));
        const Image img = make_test_image(c.w, c.h, c.channels, c.pattern);
        JpegEncodeOptions o;
        o.quality = 95;
        o.subsampling = c.sub;
        const Image back = decode(encode(img, o));
        ASSERT_EQ(back.width(), c.w);
        ASSERT_EQ(back.height(), c.h);
        ASSERT_EQ(back.channels(), c.channels);
        EXPECT_GT(jpegtest::psnr(img.view(), back.view()), c.min_psnr);
    }
}

TEST(JpegCodecTest, QualityOrdersSizeAndError) {
    const Image img = make_test_image(96, 64, 3, Pattern::noise);
    std::size_t last_size = 0;
    double last_psnr = 0;
    for (int q : {10, 50, 90, 100}) {
        JpegEncodeOptions o;
        o.quality = q;
        const auto bytes = encode(img, o);
        const double p = jpegtest::psnr(img.view(), decode(bytes).view());
        EXPECT_GT(bytes.size(), last_size) << q;
        EXPECT_GT(p, last_psnr) << q;
        last_size = bytes.size();
        last_psnr = p;
    }
}

TEST(JpegCodecTest, OutputIsDeterministic) {
    const Image img = make_test_image(50, 30, 3, Pattern::noise);
    JpegEncodeOptions o;
    o.optimize = true;
    EXPECT_EQ(encode(img, o), encode(img, o));
}

int count_restart_markers(const std::vector<std::uint8_t>& b) {
    int n = 0;
    for (std::size_t i = 0; i + 1 < b.size(); ++i) n += b[i] == 0xFF && b[i + 1] >= 0xD0 && b[i + 1] <= 0xD7;
    return n;
}

TEST(JpegCodecTest, RestartIntervalsAndOptimizedTablesKeepThePixels) {
    const Image img = make_test_image(100, 70, 3, Pattern::gradient);
    const auto plain = encode(img);
    const Image ref = decode(plain);
    JpegEncodeOptions r;
    r.restart_interval = 3;
    const auto with_rst = encode(img, r);
    // 420: 16×16 MCUs, 7 × 5 = 35 MCUs, a marker after every 3 but the last group.
    EXPECT_EQ(count_restart_markers(with_rst), 11);
    EXPECT_EQ(count_restart_markers(plain), 0);
    EXPECT_EQ(max_abs_diff(ref.view(), decode(with_rst).view()), 0);
    JpegEncodeOptions opt;
    opt.optimize = true;
    const auto optimized = encode(img, opt);
    EXPECT_LT(optimized.size(), plain.size());
    EXPECT_EQ(max_abs_diff(ref.view(), decode(optimized).view()), 0);
}

TEST(JpegCodecTest, BoxAndFancyUpsamplingDifferOnlyInChroma) {
    const Image img = make_test_image(64, 64, 3, Pattern::gradient);
    const auto bytes = encode(img);
    JpegDecodeOptions box;
    box.upsampling = JpegUpsampling::box;
    const Image a = decode(bytes), b = decode(bytes, box);
    const int d = max_abs_diff(a.view(), b.view());
    EXPECT_GT(d, 0);
    EXPECT_LT(d, 30);
}

TEST(JpegCodecTest, EncoderRefusesWhatJpegCannotStore) {
    const Image rgba = make_test_image(8, 8, 4, Pattern::flat);
    auto r = encode_jpeg(rgba.view());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::invalid_argument);
    const Image rgb = make_test_image(8, 8, 3, Pattern::flat);
    JpegEncodeOptions o;
    o.quality = 0;
    EXPECT_FALSE(encode_jpeg(rgb.view(), o).ok());
}

TEST(JpegDecoderTest, RejectsNonJpegAndReportsKinds) {
    const std::vector<std::uint8_t> junk = {1, 2, 3, 4};
    auto r = decode_jpeg(junk);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
    EXPECT_FALSE(decode_jpeg(std::span<const std::uint8_t>{}).ok());
    EXPECT_FALSE(is_jpeg(junk));
    // SOF3 (lossless) is unsupported, not corrupt.
    const std::vector<std::uint8_t> sof3 = {0xFF, 0xD8, 0xFF, 0xC3, 0x00, 0x0B, 8, 0, 8, 0, 8, 1, 1, 0x11, 0};
    auto u = decode_jpeg(sof3);
    ASSERT_FALSE(u.ok());
    EXPECT_EQ(u.error().kind, ErrorKind::unsupported_format);
}

TEST(JpegDecoderTest, HeaderSizeBeyondLimitIsRefusedBeforeAllocating) {
    const Image img = make_test_image(64, 64, 3, Pattern::gradient);
    auto bytes = encode(img);
    JpegDecodeOptions o;
    o.limits.max_pixels = 1000;
    auto r = decode_jpeg(bytes, o);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::limit_exceeded);
}

TEST(JpegDecoderTest, TinyFileDeclaringAHugeFrameIsRefused) {
    // SOI, SOF0 16000×16000 grey, EOI: four million blocks in 17 bytes.
    const std::vector<std::uint8_t> b = {0xFF, 0xD8, 0xFF, 0xC0, 0x00, 0x0B, 8,    0x3E, 0x80,
                                         0x3E, 0x80, 1,    1,    0x11, 0,    0xFF, 0xD9};
    auto r = decode_jpeg(b);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
    EXPECT_NE(r.error().message.find("too small"), std::string::npos) << r.error().message;
}

TEST(JpegDecoderTest, EveryTruncationFailsCleanlyOrDecodes) {
    const Image img = make_test_image(40, 24, 3, Pattern::noise);
    const auto bytes = encode(img);
    const Image full = decode(bytes);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        auto r = decode_jpeg(std::span(bytes).first(n));
        if (r.ok()) {
            // Only the EOI marker may be missing for a successful decode.
            EXPECT_GE(n, bytes.size() - 2) << n;
            EXPECT_EQ(max_abs_diff(full.view(), r->view()), 0);
        } else {
            EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data) << n << ": " << r.error().message;
        }
    }
}

bool has_arith_sof(const std::vector<std::uint8_t>& b) {
    for (std::size_t i = 0; i + 1 < b.size(); ++i) {
        if (b[i] == 0xFF && (b[i + 1] == 0xC9 || b[i + 1] == 0xCA)) return true;
    }
    return false;
}

// The frame header (SOF0/1/2, SOF9/10) as the marker syntax of B.1.1.2 finds it: width, height and
// component count, or nullopt when no SOF precedes the first SOS. Independent of the decoder.
struct FrameSize {
    int width, height, components;
};
std::optional<FrameSize> frame_size(const std::vector<std::uint8_t>& b) {
    std::size_t pos = 2;
    while (pos < b.size() && b[pos] == 0xFF) {
        while (pos < b.size() && b[pos] == 0xFF) ++pos;  // fill bytes
        if (pos + 3 > b.size()) return std::nullopt;
        const int m = b[pos++];
        if (m == 0xDA || m == 0xD9) return std::nullopt;
        if (m >= 0xD0 && m <= 0xD7) continue;
        const std::size_t len = std::size_t(b[pos]) << 8 | b[pos + 1];
        if ((m == 0xC0 || m == 0xC1 || m == 0xC2 || m == 0xC9 || m == 0xCA) && len >= 8 &&
            pos + 8 <= b.size())
            return FrameSize{b[pos + 5] << 8 | b[pos + 6], b[pos + 3] << 8 | b[pos + 4], b[pos + 7]};
        pos += len;
    }
    return std::nullopt;
}

// A damaged file that still decodes gives an image of exactly the size its frame header
// declares, never a stale or partial buffer.
void expect_declared_shape(const std::vector<std::uint8_t>& b, const Image& img, int trial) {
    const auto f = frame_size(b);
    ASSERT_TRUE(f.has_value()) << trial << ": decoded without a frame header";
    EXPECT_EQ(img.width(), f->width) << trial;
    EXPECT_EQ(img.height(), f->height) << trial;
    EXPECT_EQ(img.channels(), f->components) << trial;
    EXPECT_EQ(img.type(), SampleType::uint8) << trial;
    EXPECT_EQ(img.size_bytes(), std::size_t(f->width) * f->height * f->components) << trial;
}

TEST(JpegDecoderTest, DamagedBytesNeverCrash) {
    const Image img = make_test_image(48, 32, 3, Pattern::gradient);
    const auto bytes = encode(img);
    std::mt19937 gen(11);
    int failures = 0, decoded = 0;
    for (int trial = 0; trial < 300; ++trial) {
        auto b = bytes;
        for (int k = 0; k < 3; ++k) b[gen() % b.size()] = static_cast<std::uint8_t>(gen());
        auto r = decode_jpeg(b);
        if (r.ok()) {
            ++decoded;  // 48×32×3 unless the damage hit the header
            expect_declared_shape(b, *r, trial);
        } else {
            ++failures;
        }
    }
    EXPECT_GT(failures, 0);  // some damage must be detected
    EXPECT_GT(decoded, 0);   // and some damage (in the entropy-coded data) is decoded through
}

// The arithmetic-coded seeds of the fuzz corpus (cjpeg -arithmetic on a 64×48 crop: SOF9 4:2:0
// with a restart every MCU row, SOF10 4:4:4, SOF10 grey with restarts; see make_corpus.cpp).
std::vector<std::vector<std::uint8_t>> arithmetic_seeds() {
    std::vector<std::vector<std::uint8_t>> v;
    for (const char* name : {"cjpeg-arith-420-restart.jpg", "cjpeg-arith-progressive-444.jpg",
                             "cjpeg-arith-progressive-gray-restart.jpg"}) {
        std::ifstream f(std::string(IMGTOOL_SOURCE_DIR) + "/tests/fuzz/corpus/jpeg/" + name, std::ios::binary);
        v.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
        EXPECT_GT(v.back().size(), 500u) << name;
    }
    return v;
}

TEST(JpegDecoderTest, ArithmeticSeedsDecode) {
    const int channels[] = {3, 3, 1};
    const auto seeds = arithmetic_seeds();
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        EXPECT_TRUE(has_arith_sof(seeds[i])) << i;
        const Image img = decode(seeds[i]);
        EXPECT_EQ(img.width(), 64) << i;
        EXPECT_EQ(img.height(), 48) << i;
        EXPECT_EQ(img.channels(), channels[i]) << i;
    }
}

// Every prefix of an arithmetic-coded file: a corrupt-data error, or (cut inside the
// entropy-coded data, which the decoder then completes with zeros, D.2.6) an image of the shape
// the frame header declares; without only the EOI marker, the full file's pixels.
TEST(JpegDecoderTest, ArithmeticTruncationFailsCleanlyOrDecodes) {
    for (const auto& bytes : arithmetic_seeds()) {
        const Image full = decode(bytes);
        int decoded = 0;
        for (std::size_t n = 0; n < bytes.size(); ++n) {
            const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
            auto r = decode_jpeg(cut);
            if (r.ok()) {
                ++decoded;
                EXPECT_EQ(r->width(), full.width()) << n;
                EXPECT_EQ(r->height(), full.height()) << n;
                EXPECT_EQ(r->channels(), full.channels()) << n;
                if (n >= bytes.size() - 2) {
                    EXPECT_EQ(max_abs_diff(full.view(), r->view()), 0);
                }
            } else {
                EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data) << n << ": " << r.error().message;
            }
        }
        EXPECT_GT(decoded, int(bytes.size() / 2));
    }
}

// Random damage to arithmetic-coded files: a clean error or an image of the declared shape,
// never a crash (the ASan build checks the reads). Run-past-Se and magnitude overflows in the
// entropy-coded data are among the errors.
TEST(JpegDecoderTest, ArithmeticDamagedBytesNeverCrash) {
    std::mt19937 gen(21);
    int failures = 0, decoded = 0, entropy_errors = 0;
    for (const auto& bytes : arithmetic_seeds()) {
        for (int trial = 0; trial < 400; ++trial) {
            auto b = bytes;
            const int hits = 1 + int(gen() % 4);
            for (int k = 0; k < hits; ++k) b[gen() % b.size()] = static_cast<std::uint8_t>(gen());
            auto r = decode_jpeg(b);
            if (r.ok()) {
                ++decoded;
                expect_declared_shape(b, *r, trial);
            } else {
                ++failures;
                EXPECT_TRUE(r.error().kind == ErrorKind::corrupt_data ||
                            r.error().kind == ErrorKind::unsupported_format ||
                            r.error().kind == ErrorKind::limit_exceeded)
                    << r.error().message;
                if (r.error().message.find("arithmetic-coded data") != std::string::npos) {
                    ++entropy_errors;
                    EXPECT_TRUE(r.error().offset.has_value());
                }
            }
        }
    }
    EXPECT_GT(failures, 0);
    EXPECT_GT(decoded, 0);
    EXPECT_GT(entropy_errors, 0);
}

// Position of the first DAC segment's first (Tc Tb, Cs) pair.
std::size_t dac_pairs(const std::vector<std::uint8_t>& b) {
    for (std::size_t i = 0; i + 5 < b.size(); ++i) {
        if (b[i] == 0xFF && b[i + 1] == 0xCC) return i + 4;
    }
    return 0;
}

// B.2.4.3: DAC values are checked (DC L <= U, AC Kx 1..63, Tc 0 or 1, whole pairs); a DAC for
// a table index no scan can name (Tb > 3) is ignored. SOF11 (lossless arithmetic) stays
// unsupported.
TEST(JpegDecoderTest, DacSegmentIsChecked) {
    const auto bytes = arithmetic_seeds()[0];
    const std::size_t at = dac_pairs(bytes);
    ASSERT_GT(at, 0u);
    ASSERT_EQ(bytes[at], 0x00);      // DC table 0
    ASSERT_EQ(bytes[at + 2], 0x10);  // AC table 0
    const Image full = decode(bytes);
    auto with = [&](std::size_t i, std::uint8_t v) {
        auto b = bytes;
        b[i] = v;
        return decode_jpeg(b);
    };
    for (auto [i, v] : {std::pair<std::size_t, int>{at + 1, 0x12}, {at + 3, 0}, {at + 3, 64},
                        {at + 2, 0x20}, {at - 1, 0x09}}) {
        auto r = with(i, std::uint8_t(v));
        ASSERT_FALSE(r.ok()) << i << " " << v;
        EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data) << r.error().message;
        EXPECT_NE(r.error().message.find("DAC"), std::string::npos) << r.error().message;
    }
    // cjpeg writes the default values, so moving an entry to table 5 changes nothing.
    auto moved = with(at, 0x05);
    ASSERT_TRUE(moved.ok()) << moved.error().message;
    EXPECT_EQ(max_abs_diff(full.view(), moved->view()), 0);
    // Other valid conditioning for the tables used reads the data differently: an image or a
    // corrupt-data error, nothing else.
    for (auto [i, v] : {std::pair<std::size_t, int>{at + 1, 0xF0}, {at + 3, 63}, {at + 3, 1}}) {
        auto r = with(i, std::uint8_t(v));
        EXPECT_TRUE(r.ok() || r.error().kind == ErrorKind::corrupt_data) << i << " " << v;
    }
    auto sof11 = bytes;
    for (std::size_t i = 0; i + 1 < sof11.size(); ++i) {
        if (sof11[i] == 0xFF && sof11[i + 1] == 0xC9) sof11[i + 1] = 0xCB;
    }
    auto u = decode_jpeg(sof11);
    ASSERT_FALSE(u.ok());
    EXPECT_EQ(u.error().kind, ErrorKind::unsupported_format);
}

}  // namespace
}  // namespace imgtool::codec

namespace imgtool::codec {
namespace {

// The encoder's SIMD symbol data (magnitude category and bits per coefficient) equals the
// scalar computation on random blocks over the whole 8-bit range of coefficients (|v| < 2^11).
TEST(JpegSymbolsTest, SimdSymbolsEqualScalar) {
    std::mt19937 gen(31);
    for (int trial = 0; trial < 5000; ++trial) {
        alignas(32) std::int16_t coef[64];
        const int range = 1 << (trial % 12);
        for (auto& c : coef) c = static_cast<std::int16_t>(int(gen() % std::uint32_t(2 * range - 1)) - (range - 1));
        std::uint16_t a[64], b[64];
        jpeg::block_symbols(coef, a);
        jpeg::block_symbols_scalar(coef, b);
        for (int i = 0; i < 64; ++i) ASSERT_EQ(a[i], b[i]) << "coefficient " << coef[i];
    }
}

// The SIMD zigzag nonzero mask equals the scalar one, and count_bits counts what the masks say.
TEST(JpegSymbolsTest, NonzeroMasksAndTheirCountEqualScalar) {
    std::mt19937 gen(32);
    std::vector<std::uint64_t> masks;
    std::uint64_t expected = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        alignas(32) std::int16_t coef[64];
        const std::uint32_t density = 1 + std::uint32_t(trial % 8);
        for (auto& c : coef) c = gen() % density == 0 ? static_cast<std::int16_t>(int(gen() % 4095) - 2047) : 0;
        const std::uint64_t m = jpeg::zigzag_nonzero_mask(coef);
        ASSERT_EQ(m, jpeg::zigzag_nonzero_mask_scalar(coef));
        for (int k = 0; k < 64; ++k) expected += coef[k] != 0;
        masks.push_back(m);
    }
    EXPECT_EQ(jpeg::count_bits(masks.data(), masks.size()), expected);
    EXPECT_EQ(jpeg::count_bits(masks.data(), 0), 0u);
}

TEST(JpegColorTest, FastRowsEqualScalarRows) {
    std::mt19937 gen(4);
    for (int width : {1, 2, 3, 7, 16, 31, 48, 50, 64, 1000, 2049}) {
        std::vector<std::uint8_t> rgb(std::size_t(width) * 3), y(width), cb(width), cr(width),
            y2(width), cb2(width), cr2(width), out(rgb.size()), out2(rgb.size());
        for (auto& v : rgb) v = static_cast<std::uint8_t>(gen());
        jpeg::rgb_to_ycbcr_row(rgb.data(), width, y.data(), cb.data(), cr.data());
        jpeg::rgb_to_ycbcr_row_scalar(rgb.data(), width, y2.data(), cb2.data(), cr2.data());
        EXPECT_EQ(y, y2);
        EXPECT_EQ(cb, cb2);
        EXPECT_EQ(cr, cr2);
        for (auto* p : {&y, &cb, &cr}) {
            for (auto& v : *p) v = static_cast<std::uint8_t>(gen());
        }
        jpeg::ycbcr_to_rgb_row(y.data(), cb.data(), cr.data(), width, out.data());
        jpeg::ycbcr_to_rgb_row_scalar(y.data(), cb.data(), cr.data(), width, out2.data());
        EXPECT_EQ(out, out2) << width;
    }
}

// Box downsampling (the AVX2 path for 16 outputs at a time) against its definition: the mean of
// 2 resp. 2×2 samples with libjpeg's alternating biases 0, 1 resp. 1, 2.
TEST(JpegColorTest, DownsamplingFollowsTheBoxFilter) {
    std::mt19937 gen(12);
    for (int width = 1; width <= 70; ++width) {
        const std::size_t n = std::size_t(width);
        std::vector<std::uint8_t> a(2 * n), b(2 * n), h(n), v(n);
        for (auto& x : a) x = static_cast<std::uint8_t>(gen());
        for (auto& x : b) x = static_cast<std::uint8_t>(gen());
        jpeg::downsample_h2v1(a.data(), width, h.data());
        jpeg::downsample_h2v2(a.data(), b.data(), width, v.data());
        for (int i = 0; i < width; ++i) {
            const std::size_t k = 2 * std::size_t(i);
            ASSERT_EQ(h[std::size_t(i)], (a[k] + a[k + 1] + (i & 1)) >> 1) << width << " " << i;
            ASSERT_EQ(v[std::size_t(i)], (a[k] + a[k + 1] + b[k] + b[k + 1] + 1 + (i & 1)) >> 2) << width << " " << i;
        }
    }
}

// Every (Y, Cb, Cr) triple: the dispatching conversion (AVX2 when the CPU has it) equals the
// table form of libjpeg's jdcolor.c.
TEST(JpegColorTest, YcbcrToRgbIsExactForEveryTriple) {
    std::vector<std::uint8_t> y(256), cb(256), cr(256), a(256 * 3), b(256 * 3);
    for (int i = 0; i < 256; ++i) y[std::size_t(i)] = static_cast<std::uint8_t>(i);
    for (int u = 0; u < 256; ++u) {
        for (int v = 0; v < 256; ++v) {
            std::fill(cb.begin(), cb.end(), std::uint8_t(u));
            std::fill(cr.begin(), cr.end(), std::uint8_t(v));
            jpeg::ycbcr_to_rgb_row(y.data(), cb.data(), cr.data(), 256, a.data());
            jpeg::ycbcr_to_rgb_row_scalar(y.data(), cb.data(), cr.data(), 256, b.data());
            ASSERT_EQ(a, b) << "cb " << u << " cr " << v;
        }
    }
}

// Every RGB triple: the dispatching forward conversion equals the baseline-compiled one.
TEST(JpegColorTest, RgbToYcbcrIsExactForEveryTriple) {
    std::vector<std::uint8_t> rgb(256 * 3), y(256), cb(256), cr(256), y2(256), cb2(256), cr2(256);
    for (int g = 0; g < 256; ++g) {
        for (int b = 0; b < 256; ++b) {
            for (int r = 0; r < 256; ++r) {
                rgb[3 * std::size_t(r)] = std::uint8_t(r);
                rgb[3 * std::size_t(r) + 1] = std::uint8_t(g);
                rgb[3 * std::size_t(r) + 2] = std::uint8_t(b);
            }
            jpeg::rgb_to_ycbcr_row(rgb.data(), 256, y.data(), cb.data(), cr.data());
            jpeg::rgb_to_ycbcr_row_scalar(rgb.data(), 256, y2.data(), cb2.data(), cr2.data());
            ASSERT_TRUE(y == y2 && cb == cb2 && cr == cr2) << "g " << g << " b " << b;
        }
    }
}

// The h2v2 triangle filter against its definition: weights 9, 3, 3, 1 (/16) of the nearest
// input samples, libjpeg's biases 8 and 7, edge columns repeated.
TEST(JpegColorTest, FancyUpsamplingFollowsTheTriangleFilter) {
    std::mt19937 gen(8);
    std::vector<int> widths{1025, 1500};
    for (int w = 2; w <= 70; ++w) widths.push_back(w);  // the AVX2 interior's 16 columns and tails
    for (int width : widths) {
        std::vector<std::uint8_t> near(width + 1), far(width + 1), out(2 * width);
        for (auto& v : near) v = static_cast<std::uint8_t>(gen());
        for (auto& v : far) v = static_cast<std::uint8_t>(gen());
        jpeg::upsample_h2v2_fancy(near.data(), far.data(), width, out.data());
        auto sum = [&](int i) { return 3 * near[std::clamp(i, 0, width - 1)] + far[std::clamp(i, 0, width - 1)]; };
        for (int i = 0; i < width; ++i) {
            ASSERT_EQ(out[2 * i], (3 * sum(i) + sum(i - 1) + 8) >> 4) << width << " " << i;
            ASSERT_EQ(out[2 * i + 1], (3 * sum(i) + sum(i + 1) + 7) >> 4) << width << " " << i;
        }
    }
    // h2v1 (the AVX2 interior for widths above 17): 3/4 of the nearer, 1/4 of the further
    // sample with biases 1 and 2, edge outputs copy the edge input.
    for (int width = 2; width <= 80; ++width) {
        std::vector<std::uint8_t> in(std::size_t(width) + 1), out(2 * std::size_t(width));
        for (auto& v : in) v = static_cast<std::uint8_t>(gen());
        jpeg::upsample_h2v1_fancy(in.data(), width, out.data());
        for (int i = 0; i < width; ++i) {
            const int l = in[std::size_t(std::max(i - 1, 0))], r = in[std::size_t(std::min(i + 1, width - 1))];
            const int c = 3 * in[std::size_t(i)];
            ASSERT_EQ(out[2 * std::size_t(i)], i == 0 ? in[0] : (c + l + 1) >> 2) << width << " " << i;
            ASSERT_EQ(out[2 * std::size_t(i) + 1], i == width - 1 ? in[std::size_t(i)] : (c + r + 2) >> 2) << width << " " << i;
        }
    }
}

}  // namespace
}  // namespace imgtool::codec
