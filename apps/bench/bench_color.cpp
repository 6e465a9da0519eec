// The colour bench (bench_color.hpp). Each timed run converts one whole image into a buffer
// allocated beforehand, so only the conversion is timed. Conversions of an 8-bit sRGB image:
//   linear: srgb8 → linear-srgb        xyz: srgb8 → (linear) → XYZ (D65)
//   lab:    srgb8 → (linear → XYZ) → L*a*b* (D65)
// References in the same process: OpenColorIO's CPU processor with the shipped config (uint8 in,
// float out; exact = OPTIMIZATION_LOSSLESS, fast = OPTIMIZATION_DEFAULT). OCIO has no Lab: the
// lab rows time OCIO's srgb → xyz, the part of the chain it has (said in the `ocio` extra).
// lcms2 (when built with it): sRGB built-in profile → XYZ / Lab on ICC's D50 PCS (so its errors
// are measured against the D50 double reference), TYPE_RGB_8 in, float out, with default flags
// and with cmsFLAGS_NOOPTIMIZE (no precomputed 16-bit tables: its most accurate mode).
// Errors: the maximum |value − reference| over the image, the reference computed in double
// (transfer.hpp table, rgb_space.hpp matrices, lab.hpp).
#include "apps/bench/bench_color.hpp"

#include <cmath>

#include "apps/bench/inputs.hpp"
#include "apps/cli.hpp"
#include "color/image_color.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/lab.hpp"
#include "color/ocio.hpp"
#include "color/rgb_space.hpp"
#include "color/transfer.hpp"

#ifdef IMGTOOL_HAVE_LCMS2
#include <lcms2.h>
#endif

namespace imgtool::bench {
namespace {

using color::Mat3;
using color::Vec3;

enum class Target { linear, xyz, lab, xyz_d50, lab_d50 };

// ICC's D50 (cmsD50_XYZ: 0.9642, 1, 0.8249) as a chromaticity, the white of lcms2's PCS.
constexpr color::Chromaticity kIccD50{0.9642 / (0.9642 + 1 + 0.8249), 1 / (0.9642 + 1 + 0.8249)};

std::vector<double> reference(ConstImageView src, Target t) {
    const double* lin = color::srgb8_to_linear_table_f64();
    const Mat3 m = color::rgb_space(ColorSpace::srgb).to_xyz;
    const Mat3 m50 = color::bradford(color::kWhiteD65, kIccD50) * m;
    std::vector<double> out(src.pixel_count() * 3);
    std::size_t k = 0;
    for (int y = 0; y < src.height(); ++y) {
        const std::uint8_t* p = src.row_as<std::uint8_t>(y);
        for (int x = 0; x < src.width(); ++x, k += 3) {
            const Vec3 l{lin[p[3 * x]], lin[p[3 * x + 1]], lin[p[3 * x + 2]]};
            Vec3 v = l;
            switch (t) {
                case Target::linear: break;
                case Target::xyz: v = m * l; break;
                case Target::lab: v = color::xyz_to_lab(m * l); break;
                case Target::xyz_d50: v = m50 * l; break;
                case Target::lab_d50: v = color::xyz_to_lab(m50 * l, kIccD50); break;
            }
            for (int c = 0; c < 3; ++c) out[k + std::size_t(c)] = v[std::size_t(c)];
        }
    }
    return out;
}

double max_error(const float* got, const std::vector<double>& ref) {
    double worst = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
        const double d = std::fabs(double(got[i]) - ref[i]);
        if (!(d <= worst)) worst = std::isnan(d) ? INFINITY : d;
    }
    return worst;
}

struct Case {
    const char* op;
    const char* to;        // imgtool's target name
    Target target;
    const char* ocio_to;   // OCIO's target (lab: xyz, the part it has)
    Target ocio_target;
    int lcms;              // 0 none, 1 XYZ, 2 Lab
};

constexpr Case kCases[] = {
    {"linear", "linear-srgb", Target::linear, "linear-srgb", Target::linear, 0},
    {"xyz", "xyz", Target::xyz, "xyz", Target::xyz, 1},
    {"lab", "lab", Target::lab, "xyz", Target::xyz, 2},
};

struct Timed {
    Measurement m;
    double error = 0;
};

Timed measure(const std::string& name, double mp, const std::function<void()>& op,
              const TimingOptions& timing, const Image& out, const std::vector<double>& ref) {
    Timed t;
    t.m.name = name;
    t.m.unit = "MP/s";
    t.m.timing = time_operation(op, timing);
    t.m.value = mp / t.m.timing.median_s;
    t.error = max_error(out.row_as<float>(0), ref);
    return t;
}

#ifdef IMGTOOL_HAVE_LCMS2
// A whole-image lcms2 transform sRGB (8-bit) → XYZ or Lab (float), freed on scope exit.
struct LcmsTransform {
    cmsHTRANSFORM xf = nullptr;
    LcmsTransform(int kind, cmsUInt32Number flags) {
        cmsHPROFILE srgb = cmsCreate_sRGBProfile();
        cmsHPROFILE out = kind == 1 ? cmsCreateXYZProfile() : cmsCreateLab4Profile(nullptr);
        xf = cmsCreateTransform(srgb, TYPE_RGB_8, out, kind == 1 ? TYPE_XYZ_FLT : TYPE_Lab_FLT,
                                INTENT_RELATIVE_COLORIMETRIC, flags | cmsFLAGS_NOCACHE);
        cmsCloseProfile(srgb);
        cmsCloseProfile(out);
    }
    ~LcmsTransform() {
        if (xf) cmsDeleteTransform(xf);
    }
    LcmsTransform(const LcmsTransform&) = delete;
    LcmsTransform& operator=(const LcmsTransform&) = delete;
};
#endif

}  // namespace

Result<Report> run_color_bench(const ColorBenchOptions& options) {
    auto files = expand_inputs(options.inputs);
    if (!files) return files.error();
    auto cfg = color::OcioConfig::load_default(options.ocio_config);
    if (!cfg) return cfg.error();
    Report report;
    cli::Progress progress("bench color", files->size());
    for (const std::string& file : *files) {
        progress.step(file);
        auto read = read_image(file);
        if (!read) return read.error();
        auto src = convert(read->view(), SampleType::uint8, 3);  // the 8-bit sRGB RGB input
        if (!src) return src.error();
        const int w = src->width(), h = src->height();
        const double mp = double(w) * h / 1e6;
        auto out = Image::create(w, h, 3, SampleType::float32);
        auto ref_out = Image::create(w, h, 3, SampleType::float32);
        if (!out) return out.error();
        if (!ref_out) return ref_out.error();
        for (const Case& c : kCases) {
            const std::vector<double> ref = reference(src->view(), c.target);
            const std::vector<double> ocio_ref =
                c.ocio_target == c.target ? ref : reference(src->view(), c.ocio_target);
            auto ours = [&](int threads) {
                return measure("imgtool", mp, [&] {
                    (void)color::convert_image_into(src->view(), out->view(), "srgb8", c.to, {threads});
                }, options.timing, *out, ref);
            };
            const Timed one = ours(1), two = ours(2);
            auto add = [&](const std::string& variant, const Timed& mine, const Timed& theirs,
                           nlohmann::json extra) {
                Record r;
                r.area = "color";
                r.input = file;
                r.operation = c.op;
                r.variant = variant;
                r.measured = mine.m;
                r.reference = theirs.m;
                extra["err"] = mine.error;
                extra["ref_err"] = theirs.error;
                r.extra = std::move(extra);
                report.add(std::move(r));
            };
            for (auto quality : {color::OcioQuality::exact, color::OcioQuality::fast}) {
                auto proc = cfg->processor("srgb", c.ocio_to, quality);
                if (!proc) return proc.error();
                const char* qname = quality == color::OcioQuality::exact ? "ocio" : "ocio-fast";
                const Timed theirs = measure(qname, mp, [&] {
                    (void)proc->apply(src->view(), ref_out->view());
                }, options.timing, *ref_out, ocio_ref);
                nlohmann::json extra = {{"ocio", std::string("srgb8->") + c.ocio_to}};
                add(std::string("1t/") + qname, one, theirs, extra);
                if (quality == color::OcioQuality::exact) add("2t/ocio", two, theirs, extra);
            }
#ifdef IMGTOOL_HAVE_LCMS2
            if (c.lcms != 0) {
                const std::vector<double> lcms_ref =
                    reference(src->view(), c.lcms == 1 ? Target::xyz_d50 : Target::lab_d50);
                for (auto [name, flags] : {std::pair{"lcms", cmsUInt32Number{0}},
                                           std::pair{"lcms-best", cmsUInt32Number{cmsFLAGS_NOOPTIMIZE}}}) {
                    LcmsTransform xf(c.lcms, flags);
                    if (!xf.xf) {
                        return make_error(ErrorKind::invalid_argument,
                                          "lcms2 could not create the sRGB transform");
                    }
                    const Timed theirs = measure(name, mp, [&] {
                        cmsDoTransform(xf.xf, src->row(0), ref_out->row(0), cmsUInt32Number(w) * h);
                    }, options.timing, *ref_out, lcms_ref);
                    add(std::string("1t/") + name, one, theirs, {{"lcms_pcs", "D50"}});
                }
            }
#endif
        }
    }
    progress.done();
    return report;
}

}  // namespace imgtool::bench
