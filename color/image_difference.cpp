// Comparing tagged images as colours (image_difference.hpp): thin layers over convert_image
// (image_color.hpp), srgb8_to_lab (lab.hpp) and delta_e2000 (delta_e.hpp).
#include "color/image_difference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "color/core/image_convert.hpp"
#include "color/image_color.hpp"
#include "color/lab.hpp"

namespace imgtool::color {

std::string_view space_name_of(ColorSpace tag) {
    if (tag == ColorSpace::unknown) return {};
    return to_string(tag);
}

std::string source_space(ConstImageView view, std::string_view assume_unknown) {
    const std::string_view own = space_name_of(view.color_space());
    return std::string(own.empty() ? assume_unknown : own);
}

namespace {

// Same space: only the sample type changes (float, or uint8 for "srgb8").
Result<Image> retype(ConstImageView src, bool u8, ColorSpace tag) {
    const SampleType want = u8 ? SampleType::uint8 : SampleType::float32;
    auto out = src.type() == want ? Image::copy_of(src) : convert_type(src, want);
    if (!out) return out.error();
    out->set_color_space(tag);
    return out;
}

}  // namespace

Result<Image> image_in_space(ConstImageView src, std::string_view to,
                             std::string_view assume_unknown) {
    if (to == "lab" || !is_image_color_space(to)) {
        std::string known;
        for (const std::string& n : image_color_space_names())
            if (n != "lab") known += (known.empty() ? "" : ", ") + n;
        return make_error(ErrorKind::invalid_argument,
                          "cannot compare in colour space '" + std::string(to) +
                              "' (known: " + known + "; L*a*b* differences are ΔE00)");
    }
    const std::string from = source_space(src, assume_unknown);
    const bool u8 = to == "srgb8";
    const ColorSpace to_tag = color_space_tag(to);
    // "srgb8" and "srgb" are the same space (tag srgb) in different sample types.
    const bool same = from == to || (u8 && color_space_tag(from) == ColorSpace::srgb);
    if (same) return retype(src, u8, to_tag);
    if (src.channels() >= 3) return convert_image(src, from, to);
    // Grey: through RGB with Y replicated, then back to grey (the converted value of R = G = B).
    auto rgb = convert_channels(src, src.channels() == 1 ? 3 : 4);
    if (!rgb) return rgb.error();
    auto converted = convert_image(rgb->view(), from, to);
    if (!converted) return converted.error();
    auto grey = convert_channels(converted->view(), src.channels());
    if (!grey) return grey.error();
    grey->set_color_space(to_tag);
    return grey;
}

Result<Image> image_to_lab(ConstImageView src, std::string_view assume_unknown) {
    if (src.channels() < 3)
        return make_error(ErrorKind::invalid_argument,
                          "L*a*b* needs an RGB image (3 or 4 channels), not " +
                              std::to_string(src.channels()) + " channel(s)");
    return convert_image(src, source_space(src, assume_unknown), "lab");
}

Result<DeltaEComparison> delta_e2000_compare(ConstImageView a, ConstImageView b,
                                             std::string_view a_assume_unknown,
                                             std::string_view b_assume_unknown,
                                             bool want_map) {
    if (a.width() != b.width() || a.height() != b.height()) {
        return make_error(ErrorKind::size_mismatch,
                          "delta-e: cannot compare " + std::to_string(a.width()) + "x" +
                              std::to_string(a.height()) + " with " +
                              std::to_string(b.width()) + "x" + std::to_string(b.height()));
    }
    if (a.channels() < 3 || b.channels() < 3)
        return make_error(ErrorKind::invalid_argument,
                          "delta-e: CIEDE2000 needs RGB images (3 or 4 channels)");

    // One image's L*a*b*: either the exact 8-bit sRGB table (lab.hpp) on its samples, or the
    // float L*a*b* image of convert_image.
    struct Side {
        ConstImageView view;
        bool u8_srgb = false;
        Image lab;
    };
    auto prepare = [](ConstImageView v, std::string_view assume) -> Result<Side> {
        Side s;
        s.view = v;
        s.u8_srgb = v.type() == SampleType::uint8 &&
                    color_space_tag(source_space(v, assume)) == ColorSpace::srgb;
        if (!s.u8_srgb) {
            auto lab = image_to_lab(v, assume);
            if (!lab) return lab.error();
            s.lab = std::move(*lab);
        }
        return s;
    };
    auto sa = prepare(a, a_assume_unknown);
    if (!sa) return sa.error();
    auto sb = prepare(b, b_assume_unknown);
    if (!sb) return sb.error();
    auto lab_at = [](const Side& s, int x, int y) -> Vec3 {
        if (s.u8_srgb) {
            const auto* p = reinterpret_cast<const std::uint8_t*>(s.view.row(y)) +
                            std::size_t(x) * std::size_t(s.view.channels());
            return srgb8_to_lab(p[0], p[1], p[2]);
        }
        const float* p = s.lab.row_as<float>(y) + std::size_t(x) * std::size_t(s.lab.channels());
        return {p[0], p[1], p[2]};
    };

    DeltaEComparison out;
    if (want_map) {
        auto map = Image::create(a.width(), a.height(), 1, SampleType::float32);
        if (!map) return map.error();
        out.map = std::move(*map);
    }
    DeltaEStats& st = out.stats;
    st.pixels = std::size_t(a.width()) * std::size_t(a.height());
    std::vector<double> de;
    de.reserve(st.pixels);
    double sum = 0;
    for (int y = 0; y < a.height(); ++y) {
        float* m = want_map ? out.map.row_as<float>(y) : nullptr;
        for (int x = 0; x < a.width(); ++x) {
            const double d = delta_e2000(lab_at(*sa, x, y), lab_at(*sb, x, y));
            de.push_back(d);
            sum += d;
            st.max = std::max(st.max, d);
            if (m) m[x] = float(d);
        }
    }
    if (de.empty()) return out;
    st.mean = sum / double(de.size());
    // 95th percentile: the nearest-rank value ⌈0.95 n⌉ (1-based), as delta_e2000_stats.
    const std::size_t rank = std::size_t(std::ceil(0.95 * double(de.size())));
    std::nth_element(de.begin(), de.begin() + std::ptrdiff_t(rank - 1), de.end());
    st.p95 = de[rank - 1];
    return out;
}

}  // namespace imgtool::color
