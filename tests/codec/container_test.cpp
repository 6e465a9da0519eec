// The .itc container (codec/lossless/FORMAT.md): the header fields and byte layout round-trip through
// read_container_info, and hostile input — every truncation, every single-bit flip, wrong magic,
// unknown version / kind / stage ids / sample types / channel counts / flags (patched with a
// re-computed CRC, so that the field check itself is reached), trailing bytes, oversized
// dimensions and stage sizes, random bytes — gives a typed error, never a crash and never a large
// allocation. A replacement of the global operator new records the largest single request while
// a probe is active, so "no large allocation" is checked, not assumed.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "codec/lossless/chain.hpp"
#include "codec/lossless/container.hpp"
#include "codec/entropy/checksum.hpp"
#include "color/core/image.hpp"

// ---- allocation probe ---------------------------------------------------------------------------

namespace {
std::atomic<bool> g_probe_active{false};
std::atomic<std::size_t> g_largest_request{0};

void note_request(std::size_t n) {
    if (!g_probe_active.load(std::memory_order_relaxed)) return;
    std::size_t cur = g_largest_request.load(std::memory_order_relaxed);
    while (n > cur && !g_largest_request.compare_exchange_weak(cur, n)) {
    }
}

void* allocate(std::size_t n) {
    note_request(n);
    if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
    throw std::bad_alloc();
}

void* allocate_aligned(std::size_t n, std::align_val_t al) {
    note_request(n);
    void* p = nullptr;
    const std::size_t a = std::max(std::size_t(al), sizeof(void*));
    if (posix_memalign(&p, a, n == 0 ? 1 : n) != 0) throw std::bad_alloc();
    return p;
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, std::align_val_t al) { return allocate_aligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return allocate_aligned(n, al); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return allocate(n);
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return allocate(n);
    } catch (...) {
        return nullptr;
    }
}
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
    try {
        return allocate_aligned(n, al);
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
    try {
        return allocate_aligned(n, al);
    } catch (...) {
        return nullptr;
    }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace imgtool::codec {
namespace {

// Records the largest single operator-new request made while it lives.
class AllocationProbe {
public:
    AllocationProbe() {
        g_largest_request.store(0);
        g_probe_active.store(true);
    }
    ~AllocationProbe() { g_probe_active.store(false); }
    std::size_t largest() const { return g_largest_request.load(); }
};

constexpr std::size_t kLargeAllocation = std::size_t{1} << 20;  // far above any small file's needs

using Bytes = std::vector<std::uint8_t>;

// ---- helpers ------------------------------------------------------------------------------------

void set_le(Bytes& b, std::size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.at(at + i) = std::uint8_t(v >> (8 * i));
}

std::uint64_t get_le(const Bytes& b, std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t(b.at(at + i)) << (8 * i);
    return v;
}

// Rewrites the trailing CRC-32 over everything before it.
void fix_crc(Bytes& b) { set_le(b, b.size() - 4, crc32(std::span(b.data(), b.size() - 4)), 4); }

// A copy with an n-byte little-endian field at `at` set to v and the CRC recomputed.
Bytes patched(Bytes b, std::size_t at, std::uint64_t v, int n = 1) {
    set_le(b, at, v, n);
    fix_crc(b);
    return b;
}

// Field offsets (codec/lossless/FORMAT.md).
constexpr std::size_t kVersionAt = 8, kKindAt = 10, kReservedAt = 11, kWidthAt = 12,
                      kHeightAt = 16, kChannelsAt = 20, kTypeAt = 21, kColorAt = 22,
                      kFlagsAt = 23, kStageCountAt = 24, kStageIdsAt = 25;
constexpr std::size_t stage_size_at(std::size_t n, std::size_t i) { return 25 + n + 8 * i; }
constexpr std::size_t payload_len_at(std::size_t n) { return 25 + 9 * n; }
constexpr std::size_t payload_at(std::size_t n) { return 33 + 9 * n; }

Image make_image(int w, int h, int channels, SampleType type, std::uint32_t seed) {
    auto img = Image::create(w, h, channels, type, ColorSpace::srgb);
    EXPECT_TRUE(img);
    std::mt19937 rng(seed);
    std::uint8_t* p = reinterpret_cast<std::uint8_t*>(img->data());
    // Half smooth, half noise: every stage has something to do.
    for (std::size_t i = 0; i < img->size_bytes(); ++i) {
        p[i] = i < img->size_bytes() / 2 ? std::uint8_t(i / 7) : std::uint8_t(rng());
    }
    return std::move(*img);
}

ImageShape shape_of(const Image& i) { return {i.width(), i.height(), i.channels(), i.type()}; }

Chain chain_of(const std::string& text, bool rct = true) {
    auto c = parse_chain(text);
    EXPECT_TRUE(c) << text;
    Chain chain = c ? *c : Chain{};
    chain.rct = rct;
    return chain;
}

Bytes container_of(const Image& img, const std::string& chain, ColorSpace cs = ColorSpace::srgb,
                   bool rct = true) {
    auto enc = encode_chain(img.view(), chain_of(chain, rct));
    EXPECT_TRUE(enc) << enc.error().describe();
    return write_container(shape_of(img), cs, *enc);
}

// The small container most hostile-input tests start from: a 9x7 RGB image, three stages.
const Image& small_image() {
    static const Image img = make_image(9, 7, 3, SampleType::uint8, 42);
    return img;
}
const Bytes& small_container() {
    static const Bytes file = container_of(small_image(), "diff+rle+huffman");
    return file;
}
constexpr std::size_t kSmallStages = 3;

std::string kind_name(const Error& e) { return to_string(e.kind); }

template <class T>
std::string outcome(const Result<T>& r) {
    return r ? std::string("ok") : kind_name(r.error()) + ": " + r.error().describe();
}

// Both the header reader and the full decoder refuse `bytes` with `kind`; the error carries
// an offset.
void expect_refused(const Bytes& bytes, ErrorKind kind, const std::string& what) {
    auto info = read_container_info(bytes);
    ASSERT_FALSE(info) << what << ": read_container_info accepted it";
    EXPECT_EQ(kind_name(info.error()), to_string(kind)) << what << ": " << outcome(info);
    EXPECT_TRUE(info.error().offset.has_value()) << what << ": " << outcome(info);
    auto img = decode_container(bytes);
    ASSERT_FALSE(img) << what << ": decode_container accepted it";
    EXPECT_EQ(kind_name(img.error()), to_string(kind)) << what << ": " << outcome(img);
}

// ---- header fields and layout -------------------------------------------------------------------

struct HeaderCase {
    int w, h, channels;
    SampleType type;
    ColorSpace cs;
    const char* chain;
    bool rct;
};

class ContainerHeader : public ::testing::TestWithParam<HeaderCase> {};

TEST_P(ContainerHeader, FieldsRoundTripThroughReadContainerInfo) {
    const HeaderCase& c = GetParam();
    const Image img = make_image(c.w, c.h, c.channels, c.type, 7);
    auto enc = encode_chain(img.view(), chain_of(c.chain, c.rct));
    ASSERT_TRUE(enc) << enc.error().describe();
    const Bytes file = write_container(shape_of(img), c.cs, *enc);
    const std::size_t n = enc->chain.stages.size();
    // Flag bit 0 says the colour transform was applied: rct asked, diff first, 3+ channels.
    const bool applied = c.rct && std::string(c.chain).rfind("diff", 0) == 0 && c.channels >= 3;

    EXPECT_TRUE(is_container(file));
    auto info = read_container_info(file);
    ASSERT_TRUE(info) << info.error().describe();
    EXPECT_EQ(info->shape.width, c.w);
    EXPECT_EQ(info->shape.height, c.h);
    EXPECT_EQ(info->shape.channels, c.channels);
    EXPECT_EQ(info->shape.type, c.type);
    EXPECT_EQ(info->color_space, c.cs);
    EXPECT_EQ(info->chain.stages, enc->chain.stages);
    EXPECT_EQ(info->chain.to_string(), c.chain);
    EXPECT_EQ(info->chain.rct, applied);
    EXPECT_EQ(info->stage_input_bytes, enc->stage_input_bytes);
    EXPECT_EQ(info->payload_offset, payload_at(n));
    EXPECT_EQ(info->payload_bytes, enc->payload.size());
    EXPECT_EQ(file.size(), payload_at(n) + enc->payload.size() + 4);

    // The bytes, field by field, as FORMAT.md lays them out.
    const Bytes magic = {0x89, 0x49, 0x54, 0x43, 0x0D, 0x0A, 0x1A, 0x0A};
    EXPECT_TRUE(std::equal(magic.begin(), magic.end(), file.begin()));
    EXPECT_EQ(get_le(file, kVersionAt, 2), 1u);
    EXPECT_EQ(file[kKindAt], 0);
    EXPECT_EQ(file[kReservedAt], 0);
    EXPECT_EQ(get_le(file, kWidthAt, 4), std::uint64_t(c.w));
    EXPECT_EQ(get_le(file, kHeightAt, 4), std::uint64_t(c.h));
    EXPECT_EQ(file[kChannelsAt], c.channels);
    EXPECT_EQ(file[kTypeAt], c.type == SampleType::uint8 ? 0 : c.type == SampleType::uint16 ? 1 : 2);
    EXPECT_EQ(file[kColorAt], int(c.cs));
    EXPECT_EQ(file[kFlagsAt] & 1, applied ? 1 : 0);
    EXPECT_EQ(file[kStageCountAt], n);
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(file[kStageIdsAt + i], std::uint8_t(enc->chain.stages[i]));
        EXPECT_EQ(get_le(file, stage_size_at(n, i), 8), enc->stage_input_bytes[i]);
    }
    EXPECT_EQ(get_le(file, payload_len_at(n), 8), enc->payload.size());
    EXPECT_TRUE(std::equal(enc->payload.begin(), enc->payload.end(), file.begin() + payload_at(n)));
    EXPECT_EQ(get_le(file, file.size() - 4, 4), crc32(std::span(file.data(), file.size() - 4)));

    auto back = decode_container(file);
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_TRUE(same_pixels(img.view(), back->view()));
    EXPECT_EQ(back->color_space(), c.cs);
}

INSTANTIATE_TEST_SUITE_P(
    Container, ContainerHeader,
    ::testing::Values(HeaderCase{9, 7, 3, SampleType::uint8, ColorSpace::srgb, "diff+rle+huffman", true},
                      HeaderCase{1, 1, 1, SampleType::uint16, ColorSpace::unknown, "huffman", true},
                      HeaderCase{5, 3, 4, SampleType::float32, ColorSpace::linear_srgb, "deflate", false},
                      HeaderCase{17, 2, 2, SampleType::uint16, ColorSpace::xyz,
                                 "diff+rle-packbits+huffman", false},
                      HeaderCase{3, 3, 3, SampleType::uint8, ColorSpace::srgb, "diff", false},
                      HeaderCase{300, 2, 4, SampleType::uint8, ColorSpace::srgb,
                                 "rle+rle-packbits+huffman+deflate+huffman+rle+deflate+huffman",
                                 true}));

// The probe sees the allocations the decoders make: std::vector's and Image's (aligned, nothrow).
TEST(ContainerFormat, AllocationProbeSeesVectorAndImageAllocations) {
    {
        AllocationProbe probe;
        std::vector<std::uint8_t> v(3 << 20);
        EXPECT_GE(probe.largest(), v.size());
    }
    {
        AllocationProbe probe;
        auto img = Image::create(1024, 1024, 4, SampleType::uint8);
        ASSERT_TRUE(img);
        EXPECT_GE(probe.largest(), img->size_bytes());
    }
    AllocationProbe probe;
    EXPECT_EQ(probe.largest(), 0u);
}

TEST(ContainerFormat, Crc32IsZlibs) {
    const std::string check = "123456789";
    EXPECT_EQ(crc32(std::span(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
              0xCBF43926u);
}

TEST(ContainerFormat, IsContainerLooksAtTheMagicOnly) {
    EXPECT_TRUE(is_container(small_container()));
    EXPECT_FALSE(is_container(Bytes{}));
    EXPECT_FALSE(is_container(Bytes(small_container().begin(), small_container().begin() + 7)));
    EXPECT_TRUE(is_container(Bytes(small_container().begin(), small_container().begin() + 8)));
    const Bytes png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0, 0, 0, 13};
    EXPECT_FALSE(is_container(png));
}

// ---- hostile input ------------------------------------------------------------------------------

TEST(ContainerHostile, EveryTruncationIsCorruptData) {
    const Bytes& file = small_container();
    ASSERT_TRUE(decode_container(file));
    AllocationProbe probe;
    for (std::size_t n = 0; n < file.size(); ++n) {
        expect_refused(Bytes(file.begin(), file.begin() + std::ptrdiff_t(n)), ErrorKind::corrupt_data,
                       "prefix of " + std::to_string(n) + " of " + std::to_string(file.size()) +
                           " bytes");
    }
    EXPECT_LT(probe.largest(), kLargeAllocation);
}

// Every single-bit flip is refused by read_container_info (the CRC covers every byte) with
// corrupt_data and an offset. A flip in the width or height fields can instead give dimensions
// beyond the pixel limit, which the reader checks before the CRC (documented as limit_exceeded in
// container.hpp); those are counted and allowed, nothing else is.
TEST(ContainerHostile, EverySingleBitFlipIsCorruptData) {
    const Bytes& file = small_container();
    AllocationProbe probe;
    int limit_in_dimensions = 0, crc_mismatches = 0;
    for (std::size_t byte = 0; byte < file.size(); ++byte) {
        for (int bit = 0; bit < 8; ++bit) {
            Bytes f = file;
            f[byte] ^= std::uint8_t(1u << bit);
            const std::string what = "bit " + std::to_string(bit) + " of byte " + std::to_string(byte);
            auto info = read_container_info(f);
            ASSERT_FALSE(info) << what;
            EXPECT_TRUE(info.error().offset.has_value()) << what << ": " << outcome(info);
            const bool in_dimensions = byte >= kWidthAt && byte < kChannelsAt;
            if (in_dimensions && info.error().kind == ErrorKind::limit_exceeded) {
                ++limit_in_dimensions;
            } else {
                EXPECT_EQ(kind_name(info.error()), "corrupt-data") << what << ": " << outcome(info);
            }
            if (info.error().message.find("CRC") != std::string::npos) ++crc_mismatches;
            auto img = decode_container(f);
            ASSERT_FALSE(img) << what;
            EXPECT_EQ(img.error().kind, info.error().kind) << what;
        }
    }
    EXPECT_LT(probe.largest(), kLargeAllocation);
    // Every flip in the stage sizes and the payload is reported as a CRC mismatch.
    EXPECT_GE(crc_mismatches, int(8 * (file.size() - stage_size_at(kSmallStages, 0) - 8 - 4)));
    RecordProperty("flips_limit_exceeded_in_dimensions", limit_in_dimensions);
}

TEST(ContainerHostile, WrongMagicIsCorruptDataAtOffsetZero) {
    const Bytes& file = small_container();
    for (std::size_t i = 0; i < 8; ++i) {
        for (std::uint8_t v : {std::uint8_t(0), std::uint8_t(file[i] ^ 0x20), std::uint8_t(0xFF)}) {
            if (v == file[i]) continue;
            Bytes f = file;
            f[i] = v;
            EXPECT_FALSE(is_container(f));
            auto info = read_container_info(f);
            ASSERT_FALSE(info);
            EXPECT_EQ(info.error().kind, ErrorKind::corrupt_data);
            EXPECT_EQ(info.error().offset, std::optional<std::uint64_t>(0));
            EXPECT_NE(info.error().message.find("magic"), std::string::npos) << info.error().message;
        }
    }
    Bytes png = file;
    std::copy_n("\x89PNG\r\n\x1a\n", 8, png.begin());
    expect_refused(png, ErrorKind::corrupt_data, "PNG signature");
    // CR/LF conversion of the magic's \r\n.
    Bytes crlf = file;
    crlf.erase(crlf.begin() + 4);
    expect_refused(crlf, ErrorKind::corrupt_data, "CR dropped");
    expect_refused(Bytes{}, ErrorKind::corrupt_data, "empty");
}

TEST(ContainerHostile, UnknownVersionIsRefusedByTheVersionCheck) {
    for (std::uint64_t v : {0u, 2u, 0x100u, 0xFFFFu}) {
        const Bytes f = patched(small_container(), kVersionAt, v, 2);
        expect_refused(f, ErrorKind::corrupt_data, "version " + std::to_string(v));
        auto info = read_container_info(f);
        ASSERT_FALSE(info);
        EXPECT_EQ(info.error().offset, std::optional<std::uint64_t>(kVersionAt));
        EXPECT_NE(info.error().message.find("version " + std::to_string(v)), std::string::npos)
            << info.error().message;
    }
}

// One header byte patched (CRC recomputed): refused at that byte's offset.
void expect_field_refused(std::size_t at, std::uint8_t value, const std::string& mentions,
                          const Bytes& base = small_container()) {
    const Bytes f = patched(base, at, value);
    const std::string what = "byte " + std::to_string(at) + " = " + std::to_string(value);
    expect_refused(f, ErrorKind::corrupt_data, what);
    auto info = read_container_info(f);
    ASSERT_FALSE(info) << what;
    EXPECT_EQ(info.error().offset, std::optional<std::uint64_t>(at)) << what << ": " << outcome(info);
    EXPECT_NE(info.error().message.find(mentions), std::string::npos)
        << what << ": " << info.error().message;
}

TEST(ContainerHostile, UnknownKindIsRefused) {
    for (std::uint8_t v : {2, 3, 255}) expect_field_refused(kKindAt, v, "kind");
    // Kind 1 is a frame sequence: not a single image, so this reader refuses it too.
    expect_field_refused(kKindAt, 1, "sequence");
}

TEST(ContainerHostile, ChannelCountsOutside1To4AreRefused) {
    for (std::uint8_t v : {0, 5, 255}) expect_field_refused(kChannelsAt, v, "channel");
}

TEST(ContainerHostile, UnknownSampleTypeIsRefused) {
    for (std::uint8_t v : {3, 4, 255}) expect_field_refused(kTypeAt, v, "sample type");
}

TEST(ContainerHostile, UnknownColourSpaceIsRefused) {
    for (std::uint8_t v : {std::uint8_t(int(kLastColorSpace) + 1), std::uint8_t(255)})
        expect_field_refused(kColorAt, v, "colour space");
}

TEST(ContainerHostile, UnknownFlagsAreRefused) {
    for (std::uint8_t v : {2, 3, 0x80, 0xFF}) expect_field_refused(kFlagsAt, v, "flags");
}

TEST(ContainerHostile, UnknownStageIdsAreRefused) {
    // 7 (huffman4) is a known stage since issue 17; 6 is reserved for ctx.
    for (std::size_t i = 0; i < kSmallStages; ++i) {
        for (std::uint8_t v : {0, 8, 255}) {
            expect_field_refused(kStageIdsAt + i, v, "stage id " + std::to_string(v));
        }
        // 6 (ctx) is a known id: the header parses, but the chain or its stream is refused.
        auto decoded = decode_container(patched(small_container(), kStageIdsAt + i, 6));
        ASSERT_FALSE(decoded) << "stage id 6 at " << i;
        EXPECT_EQ(decoded.error().kind, ErrorKind::corrupt_data);
    }
}

TEST(ContainerHostile, BadStageCountsAreRefused) {
    for (std::uint8_t v : {0, 9, 255}) {
        expect_refused(patched(small_container(), kStageCountAt, v), ErrorKind::corrupt_data,
                       "stage count " + std::to_string(v));
    }
    // A count that disagrees with the table (the bytes are then read at other offsets).
    for (std::uint8_t v : {1, 2, 4, 8}) {
        expect_refused(patched(small_container(), kStageCountAt, v), ErrorKind::corrupt_data,
                       "stage count " + std::to_string(v));
    }
}

TEST(ContainerHostile, DiffOnlyFirstAndNeverOnFloat) {
    // diff+rle+huffman -> rle+diff+huffman.
    Bytes f = small_container();
    std::swap(f[kStageIdsAt], f[kStageIdsAt + 1]);
    fix_crc(f);
    expect_refused(f, ErrorKind::corrupt_data, "diff second");
    // The same stages, declared as float samples.
    expect_refused(patched(small_container(), kTypeAt, 2), ErrorKind::corrupt_data, "diff on float");
}

TEST(ContainerHostile, TrailingBytesAfterTheCrcAreRefused) {
    for (std::size_t extra : {1u, 3u, 4u, 100u}) {
        Bytes f = small_container();
        f.insert(f.end(), extra, 0);
        expect_refused(f, ErrorKind::corrupt_data, std::to_string(extra) + " trailing bytes");
    }
    // Trailing bytes that end in a valid CRC of everything before them.
    for (std::size_t extra : {1u, 4u, 100u}) {
        Bytes f = small_container();
        f.insert(f.end(), extra, 0);
        fix_crc(f);
        expect_refused(f, ErrorKind::corrupt_data,
                       std::to_string(extra) + " trailing bytes with a CRC after them");
        auto info = read_container_info(f);
        ASSERT_FALSE(info);
        EXPECT_NE(info.error().message.find("unexpected bytes"), std::string::npos)
            << info.error().message;
    }
}

TEST(ContainerHostile, PayloadLengthThatDisagreesWithTheFileIsRefused) {
    const std::uint64_t p = get_le(small_container(), payload_len_at(kSmallStages), 8);
    for (std::uint64_t v : {std::uint64_t(0), p - 1, p + 1, p + 4, std::uint64_t(1) << 40,
                            ~std::uint64_t(0), ~std::uint64_t(0) - 3}) {
        expect_refused(patched(small_container(), payload_len_at(kSmallStages), v, 8),
                       ErrorKind::corrupt_data, "payload length " + std::to_string(v));
    }
}

// Dimensions beyond the limits: refused from the header, before anything is allocated.
TEST(ContainerHostile, OversizedDimensionsAreRefusedBeforeAllocating) {
    struct Dims {
        std::uint32_t w, h;
    };
    for (Dims d : {Dims{0x7FFFFFFF, 0x7FFFFFFF}, Dims{100000, 100000}, Dims{0x7FFFFFFF, 1},
                   Dims{1, 0x7FFFFFFF}, Dims{65536, 65536}, Dims{16384, 16385}}) {
        for (const char* chain : {"diff+rle+huffman", "huffman", "deflate"}) {
            Bytes f = container_of(small_image(), chain);
            set_le(f, kWidthAt, d.w, 4);
            set_le(f, kHeightAt, d.h, 4);
            fix_crc(f);
            const std::string what =
                std::string(chain) + " " + std::to_string(d.w) + "x" + std::to_string(d.h);
            AllocationProbe probe;
            auto info = read_container_info(f);
            ASSERT_FALSE(info) << what;
            EXPECT_TRUE(info.error().kind == ErrorKind::limit_exceeded ||
                        info.error().kind == ErrorKind::corrupt_data)
                << what << ": " << outcome(info);
            EXPECT_TRUE(info.error().offset.has_value()) << what;
            auto img = decode_container(f);
            ASSERT_FALSE(img) << what;
            EXPECT_TRUE(img.error().kind == ErrorKind::limit_exceeded ||
                        img.error().kind == ErrorKind::corrupt_data)
                << what << ": " << outcome(img);
            EXPECT_LT(probe.largest(), kLargeAllocation) << what;
        }
    }
    // Out of the format's range (above 2^31 - 1, or 0).
    for (std::uint64_t w : {std::uint64_t(0x80000000u), std::uint64_t(0xFFFFFFFFu), std::uint64_t(0)}) {
        expect_refused(patched(small_container(), kWidthAt, w, 4), ErrorKind::corrupt_data,
                       "width " + std::to_string(w));
        expect_refused(patched(small_container(), kHeightAt, w, 4), ErrorKind::corrupt_data,
                       "height " + std::to_string(w));
    }
}

// Dimensions within the limits that the payload cannot fill: the header is well formed, the
// decode fails, and no image-sized buffer is allocated for a file of ~150 bytes.
TEST(ContainerHostile, LargeDimensionsTheFileCannotFillAllocateNothingLarge) {
    for (const char* chain : {"diff+rle+huffman", "huffman", "rle-packbits", "deflate"}) {
        Bytes f = container_of(small_image(), chain);
        set_le(f, kWidthAt, 16384, 4);
        set_le(f, kHeightAt, 16384, 4);
        fix_crc(f);
        AllocationProbe probe;
        auto info = read_container_info(f);
        ASSERT_TRUE(info) << chain << ": " << outcome(info);
        auto img = decode_container(f);
        ASSERT_FALSE(img) << chain;
        EXPECT_EQ(img.error().kind, ErrorKind::corrupt_data) << chain << ": " << outcome(img);
        EXPECT_LT(probe.largest(), kLargeAllocation) << chain;
    }
}

// The same with stage sizes that agree with the (fake) dimensions: a ~150-byte file that states a
// 4096x4096 RGB image (48 MiB of samples). Its payload can produce at most a few hundred KiB, so
// decoding must fail without allocating anything near the stated size.
TEST(ContainerHostile, ConsistentFakeSizesInATinyFileAllocateNothingLarge) {
    constexpr std::uint64_t kW = 4096, kH = 4096, kRaw = kW * kH * 3;
    for (const char* chain : {"deflate", "diff+deflate", "huffman", "rle", "rle-packbits",
                              "diff+rle+huffman", "diff+huffman"}) {
        const Chain c = chain_of(chain);
        Bytes f = container_of(small_image(), chain);
        const std::size_t n = c.stages.size();
        set_le(f, kWidthAt, kW, 4);
        set_le(f, kHeightAt, kH, 4);
        // Every stage claims the size it would have for an image of this size: raw for the
        // first (H + raw after diff), as much for the stages after it.
        const bool diff = c.stages.front() == Stage::diff;
        for (std::size_t i = 0; i < n; ++i) {
            set_le(f, stage_size_at(n, i), diff && i > 0 ? kRaw + kH : kRaw, 8);
        }
        fix_crc(f);
        AllocationProbe probe;
        auto img = decode_container(f);
        const std::size_t largest = probe.largest();
        ASSERT_FALSE(img) << chain;
        EXPECT_EQ(img.error().kind, ErrorKind::corrupt_data) << chain << ": " << outcome(img);
        EXPECT_LT(largest, kLargeAllocation)
            << chain << ": a " << f.size() << "-byte file made the decoder request " << largest
            << " bytes at once";
    }
}

// Stage sizes beyond the decoder's bound (2 raw + 64 KiB + height): limit_exceeded, nothing
// allocated. For the diff stage, whose size must equal the image's, corrupt_data is right too.
TEST(ContainerHostile, HugeStageSizesAreLimitExceededWithoutAllocating) {
    for (const char* chain : {"diff+rle+huffman", "huffman", "rle-packbits+deflate"}) {
        const Chain c = chain_of(chain);
        const std::size_t n = c.stages.size();
        const Bytes base = container_of(small_image(), chain);
        for (std::size_t i = 0; i < n; ++i) {
            for (std::uint64_t v : {std::uint64_t(1) << 62, ~std::uint64_t(0), std::uint64_t(1) << 40,
                                    std::uint64_t(2 * 189 + 65536 + 7 + 1)}) {
                const Bytes f = patched(base, stage_size_at(n, i), v, 8);
                const std::string what = std::string(chain) + " stage " + std::to_string(i) +
                                         " size " + std::to_string(v);
                AllocationProbe probe;
                auto info = read_container_info(f);
                ASSERT_TRUE(info) << what << ": " << outcome(info);
                EXPECT_EQ(info->stage_input_bytes[i], v);
                auto img = decode_container(f);
                ASSERT_FALSE(img) << what;
                if (c.stages[i] == Stage::diff) {
                    EXPECT_TRUE(img.error().kind == ErrorKind::limit_exceeded ||
                                img.error().kind == ErrorKind::corrupt_data)
                        << what << ": " << outcome(img);
                } else {
                    EXPECT_EQ(kind_name(img.error()), "limit-exceeded") << what << ": " << outcome(img);
                }
                EXPECT_LT(probe.largest(), kLargeAllocation) << what;
            }
        }
    }
}

// Stage sizes that are wrong but plausible: the stage decodes to another size, corrupt_data.
TEST(ContainerHostile, WrongSmallStageSizesAreCorruptData) {
    for (const char* chain : {"diff+rle+huffman", "diff+rle-packbits+huffman", "diff+deflate",
                              "huffman", "rle", "rle-packbits", "deflate", "rle+huffman",
                              "huffman+deflate"}) {
        const Chain c = chain_of(chain);
        const std::size_t n = c.stages.size();
        const Bytes base = container_of(small_image(), chain);
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint64_t right = get_le(base, stage_size_at(n, i), 8);
            for (std::uint64_t v : {std::uint64_t(0), std::uint64_t(1), right - 1, right + 1,
                                    right / 2, right + 3, 2 * right}) {
                if (v == right) continue;
                const Bytes f = patched(base, stage_size_at(n, i), v, 8);
                const std::string what = std::string(chain) + " stage " + std::to_string(i) + " (" +
                                         std::string(to_string(c.stages[i])) + ") size " +
                                         std::to_string(v) + " instead of " + std::to_string(right);
                auto info = read_container_info(f);
                ASSERT_TRUE(info) << what << ": " << outcome(info);
                auto img = decode_container(f);
                ASSERT_FALSE(img) << what;
                EXPECT_EQ(kind_name(img.error()), "corrupt-data") << what << ": " << outcome(img);
            }
        }
    }
}

// Random bytes behind the magic (some with a valid version and CRC, some with a real header and
// a random payload): never a crash, always a typed error, nothing large allocated.
TEST(ContainerHostile, RandomBytesAfterTheMagicNeverCrash) {
    std::mt19937 rng(2024);
    const Bytes& real = small_container();
    const std::size_t header = payload_at(kSmallStages);
    AllocationProbe probe;
    int accepted = 0;
    for (int iter = 0; iter < 6000; ++iter) {
        Bytes f;
        switch (iter % 3) {
            case 0: {  // magic + noise
                f.assign(real.begin(), real.begin() + 8);
                const std::size_t len = rng() % 200;
                for (std::size_t i = 0; i < len; ++i) f.push_back(std::uint8_t(rng()));
                break;
            }
            case 1: {  // magic + version 1 + kind 0 + noise, CRC fixed
                f.assign(real.begin(), real.begin() + 12);
                const std::size_t len = 30 + rng() % 200;
                for (std::size_t i = 0; i < len; ++i) f.push_back(std::uint8_t(rng()));
                // Plausible small fields, so that more of the reader runs.
                f[kChannelsAt] = std::uint8_t(1 + rng() % 4);
                f[kTypeAt] = std::uint8_t(rng() % 3);
                f[kColorAt] = std::uint8_t(rng() % 4);
                f[kFlagsAt] = std::uint8_t(rng() % 2);
                fix_crc(f);
                break;
            }
            default: {  // the real header with random stage sizes and a random payload
                f.assign(real.begin(), real.begin() + std::ptrdiff_t(header));
                const std::size_t len = rng() % 300;
                for (std::size_t i = 0; i < kSmallStages; ++i) {
                    set_le(f, stage_size_at(kSmallStages, i), rng() % 4 == 0 ? 189 : rng() % 600, 8);
                }
                set_le(f, payload_len_at(kSmallStages), len, 8);
                for (std::size_t i = 0; i < len + 4; ++i) f.push_back(std::uint8_t(rng()));
                fix_crc(f);
                break;
            }
        }
        auto img = decode_container(f);
        if (img) {
            ++accepted;
            auto info = read_container_info(f);
            ASSERT_TRUE(info);
            EXPECT_EQ(img->width(), info->shape.width);
            EXPECT_EQ(img->height(), info->shape.height);
            continue;
        }
        EXPECT_TRUE(img.error().kind == ErrorKind::corrupt_data ||
                    img.error().kind == ErrorKind::limit_exceeded)
            << "iteration " << iter << ": " << outcome(img);
    }
    EXPECT_LT(probe.largest(), kLargeAllocation);
    RecordProperty("accepted", accepted);
}

// A real container whose payload bytes are mutated (CRC fixed, so the decoders see the damage):
// each mutation is decoded to some image or refused as corrupt data; never a crash.
TEST(ContainerHostile, MutatedPayloadsWithValidCrcNeverCrash) {
    std::mt19937 rng(77);
    for (const char* chain : {"diff+rle+huffman", "diff+rle-packbits+huffman", "diff+deflate",
                              "rle", "rle-packbits", "huffman"}) {
        const Bytes base = container_of(small_image(), chain);
        const std::size_t n = chain_of(chain).stages.size();
        const std::size_t first = payload_at(n), count = base.size() - 4 - first;
        AllocationProbe probe;
        for (int iter = 0; iter < 1500; ++iter) {
            Bytes f = base;
            const int edits = 1 + int(rng() % 3);
            for (int e = 0; e < edits; ++e) {
                const std::size_t at = first + rng() % count;
                f[at] = rng() % 2 ? std::uint8_t(rng()) : std::uint8_t(f[at] ^ (1u << (rng() % 8)));
            }
            fix_crc(f);
            auto img = decode_container(f);
            if (img) {
                EXPECT_EQ(img->width(), 9);
                EXPECT_EQ(img->height(), 7);
                EXPECT_EQ(img->channels(), 3);
                continue;
            }
            EXPECT_TRUE(img.error().kind == ErrorKind::corrupt_data ||
                        img.error().kind == ErrorKind::limit_exceeded)
                << chain << " iteration " << iter << ": " << outcome(img);
        }
        EXPECT_LT(probe.largest(), kLargeAllocation) << chain;
    }
}

}  // namespace
}  // namespace imgtool::codec
