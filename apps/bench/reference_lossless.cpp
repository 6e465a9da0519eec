// The list of reference lossless coders the codec bench runs (see reference_lossless.hpp).
#include "apps/bench/reference_lossless.hpp"

namespace imgtool::bench {

std::vector<ReferenceCoder> lossless_references(ConstImageView image) {
    std::vector<ReferenceCoder> refs;
    if (image.type() != SampleType::uint8) return refs;
    const int ch = image.channels();
    if (charls_available() && (ch == 1 || ch == 3))
        refs.push_back({"jpeg-ls", "charls", charls_coder(image, CharlsInterleave::line)});
    if (webp_available() && (ch == 3 || ch == 4)) refs.push_back({"webp", "libwebp", webp_coder(image)});
    if (jxl_available() && ch != 2) {
        refs.push_back({"jxl-e3", "libjxl", jxl_coder(image, 3)});
        refs.push_back({"jxl-e7", "libjxl", jxl_coder(image, 7)});
    }
    return refs;
}

}  // namespace imgtool::bench
