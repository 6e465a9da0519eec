#include "quantize/palette.hpp"

#include "color/core/image_convert.hpp"

namespace imgtool::quantize {

namespace {

template <class E, std::size_t N>
Result<E> parse_name(std::string_view name, const std::pair<std::string_view, E> (&table)[N],
                     const char* what) {
    std::string choices;
    for (const auto& [text, value] : table) {
        if (text == name) return value;
        choices += (choices.empty() ? "" : ", ") + std::string(text);
    }
    return make_error(ErrorKind::invalid_argument,
                      "unknown " + std::string(what) + " '" + std::string(name) + "' (choose " +
                          choices + ")");
}

constexpr std::pair<std::string_view, Method> kMethods[] = {{"popularity", Method::popularity},
                                                            {"median-cut", Method::median_cut},
                                                            {"octree", Method::octree},
                                                            {"kmeans", Method::kmeans}};
constexpr std::pair<std::string_view, Space> kSpaces[] = {{"rgb", Space::rgb},
                                                          {"weighted", Space::weighted},
                                                          {"linear", Space::linear},
                                                          {"lab", Space::lab}};
constexpr std::pair<std::string_view, Dither> kDithers[] = {{"none", Dither::none},
                                                            {"fs", Dither::floyd_steinberg},
                                                            {"bayer4", Dither::bayer4},
                                                            {"bayer8", Dither::bayer8}};

template <class E, std::size_t N>
std::string_view name_of(E value, const std::pair<std::string_view, E> (&table)[N]) {
    for (const auto& [text, v] : table)
        if (v == value) return text;
    return "?";
}

}  // namespace

std::string_view to_string(Method m) { return name_of(m, kMethods); }
std::string_view to_string(Space s) { return name_of(s, kSpaces); }
std::string_view to_string(Dither d) { return name_of(d, kDithers); }
Result<Method> parse_method(std::string_view name) { return parse_name(name, kMethods, "method"); }
Result<Space> parse_space(std::string_view name) { return parse_name(name, kSpaces, "space"); }
Result<Dither> parse_dither(std::string_view name) { return parse_name(name, kDithers, "dither"); }

Status validate(const QuantizeOptions& o) {
    if (o.colors < 1 || o.colors > kMaxPaletteSize)
        return make_error(ErrorKind::invalid_argument,
                          "colours must be 1..256, not " + std::to_string(o.colors));
    if (o.kmeans_max_iterations < 1)
        return make_error(ErrorKind::invalid_argument, "k-means needs at least one iteration");
    if (!(o.kmeans_tolerance >= 0))
        return make_error(ErrorKind::invalid_argument, "k-means tolerance must be >= 0");
    if (o.threads < 0) return make_error(ErrorKind::invalid_argument, "threads must be >= 0");
    return Status::success();
}

Result<Image> to_rgb8(ConstImageView src) {
    if (src.empty()) return make_error(ErrorKind::invalid_argument, "the image is empty");
    const int channels = has_alpha(src.channels()) ? 4 : 3;
    if (src.type() == SampleType::uint8 && src.channels() == channels) return Image::copy_of(src);
    return convert(src, SampleType::uint8, channels);
}

Result<Image> expand(const IndexedImage& ix) {
    const int ch = ix.palette.has_alpha ? 4 : 3;
    if (ix.indices.size() != std::size_t(ix.width) * std::size_t(ix.height))
        return make_error(ErrorKind::size_mismatch, "index count does not match the image size");
    auto img = Image::create(ix.width, ix.height, ch, SampleType::uint8, ColorSpace::srgb);
    if (!img) return img.error();
    auto* out = reinterpret_cast<std::uint8_t*>(img->data());
    for (std::size_t i = 0; i < ix.indices.size(); ++i) {
        if (ix.indices[i] >= ix.palette.entries.size())
            return make_error(ErrorKind::corrupt_data, "index beyond the palette");
        const Rgba8 c = ix.palette.entries[ix.indices[i]];
        out[0] = c.r;
        out[1] = c.g;
        out[2] = c.b;
        if (ch == 4) out[3] = c.a;
        out += ch;
    }
    return std::move(*img);
}

}  // namespace imgtool::quantize
