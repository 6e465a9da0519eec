// Names of sample types.
#include "color/core/sample_type.hpp"

namespace imgtool {

std::string_view to_string(SampleType t) {
    switch (t) {
        case SampleType::uint8: return "uint8";
        case SampleType::uint16: return "uint16";
        case SampleType::float32: return "float";
    }
    return "unknown";
}

std::optional<SampleType> parse_sample_type(std::string_view name) {
    if (name == "uint8" || name == "u8") return SampleType::uint8;
    if (name == "uint16" || name == "u16") return SampleType::uint16;
    if (name == "float" || name == "float32" || name == "f32") return SampleType::float32;
    return std::nullopt;
}

}  // namespace imgtool
