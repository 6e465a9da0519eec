// Benchmark timing (warm-up + median of ≥ 5 runs) and result output.
#include "apps/bench/harness.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

#include "color/core/file_io.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::bench {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

namespace {

Timing summarise(const std::vector<double>& seconds) {
    Timing t;
    t.runs = int(seconds.size());
    t.median_s = median(seconds);
    t.min_s = *std::min_element(seconds.begin(), seconds.end());
    t.max_s = *std::max_element(seconds.begin(), seconds.end());
    return t;
}

}  // namespace

std::vector<Timing> time_interleaved(std::span<const std::function<void()>> ops,
                                     const TimingOptions& options) {
    using clock = std::chrono::steady_clock;
    for (int i = 0; i < options.warmup_runs; ++i) {
        for (const auto& op : ops) op();
    }
    std::vector<std::vector<double>> seconds(ops.size());
    std::vector<double> total(ops.size(), 0.0);
    const std::size_t runs = std::size_t(std::max(5, options.runs));
    auto done = [&] {
        for (std::size_t k = 0; k < ops.size(); ++k) {
            if (seconds[k].size() >= 1000) return true;
            if (seconds[k].size() < runs || total[k] < options.min_seconds) return false;
        }
        return true;
    };
    while (!done()) {
        for (std::size_t k = 0; k < ops.size(); ++k) {
            auto t0 = clock::now();
            ops[k]();
            const double s = std::chrono::duration<double>(clock::now() - t0).count();
            seconds[k].push_back(s);
            total[k] += s;
        }
    }
    std::vector<Timing> out;
    for (const auto& s : seconds) out.push_back(summarise(s));
    return out;
}

Timing time_operation(const std::function<void()>& op, const TimingOptions& options) {
    using clock = std::chrono::steady_clock;
    for (int i = 0; i < options.warmup_runs; ++i) op();
    std::vector<double> seconds;
    double total = 0;
    const int runs = std::max(5, options.runs);
    while (int(seconds.size()) < runs || total < options.min_seconds) {
        auto t0 = clock::now();
        op();
        double s = std::chrono::duration<double>(clock::now() - t0).count();
        seconds.push_back(s);
        total += s;
        if (seconds.size() >= 1000) break;
    }
    return summarise(seconds);
}

std::optional<double> Record::ratio() const {
    if (!reference || reference->value == 0) return std::nullopt;
    return measured.value / reference->value;
}

namespace {
nlohmann::json measurement_json(const Measurement& m) {
    return {{"name", m.name},
            {"value", m.value},
            {"unit", m.unit},
            {"median_s", m.timing.median_s},
            {"min_s", m.timing.min_s},
            {"max_s", m.timing.max_s},
            {"runs", m.timing.runs}};
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}
}  // namespace

nlohmann::json Record::to_json() const {
    nlohmann::json j{{"area", area},
                     {"input", input},
                     {"operation", operation},
                     {"variant", variant},
                     {"measured", measurement_json(measured)}};
    if (reference) {
        j["reference"] = measurement_json(*reference);
        if (auto r = ratio()) j["ratio"] = *r;
    }
    for (auto& [k, v] : extra.items()) j[k] = v;
    return j;
}

void Report::print_table() const {
    // The text columns as wide as their longest entry (plus a space), so none runs into the next.
    auto short_input = [](std::string input) {
        if (auto slash = input.find_last_of('/'); slash != std::string::npos) input = input.substr(slash + 1);
        return input.substr(0, 40);
    };
    int wi = 6, wo = 3, wv = 8;
    for (const Record& r : records_) {
        wi = std::max(wi, int(short_input(r.input).size()) + 1);
        wo = std::max(wo, int(r.operation.size()) + 1);
        wv = std::max(wv, int(r.variant.size()) + 1);
    }
    std::cout << std::left << std::setw(wi) << "input" << std::setw(wo) << "op" << std::setw(wv)
              << "variant" << std::right << std::setw(12) << "imgtool" << std::setw(10)
              << "median" << std::setw(10) << "min" << std::setw(12) << "reference" << std::setw(8) << "ratio"
              << "  extra\n";
    for (const Record& r : records_) {
        std::cout << std::left << std::setw(wi) << short_input(r.input) << std::setw(wo)
                  << r.operation << std::setw(wv) << r.variant << std::right << std::setw(12)
                  << (fixed(r.measured.value, 1) + " " + r.measured.unit).substr(0, 12)
                  << std::setw(10) << (fixed(r.measured.timing.median_s * 1e3, 2) + "ms")
                  << std::setw(10) << (fixed(r.measured.timing.min_s * 1e3, 2) + "ms");
        if (r.reference) {
            std::cout << std::setw(12)
                      << (fixed(r.reference->value, 1) + " " + r.reference->unit).substr(0, 12)
                      << std::setw(8) << fixed(r.ratio().value_or(0), 2);
        } else {
            std::cout << std::setw(12) << "-" << std::setw(8) << "-";
        }
        std::cout << " ";
        for (auto& [k, v] : r.extra.items()) {
            std::cout << " " << k << "=";
            if (v.is_string()) {
                std::cout << v.get<std::string>();
            } else if (v.is_number_float()) {
                std::cout << std::setprecision(4) << v.get<double>() << std::setprecision(6);
            } else {
                std::cout << v.dump();
            }
        }
        std::cout << "\n";
    }
}

void Report::print_json_lines() const {
    for (const Record& r : records_) std::cout << r.to_json().dump() << "\n";
}

Status Report::write_csv(const std::string& path) const {
    // Extra keys become columns (the union over all records, in first-seen order).
    std::vector<std::string> extra_keys;
    for (const Record& r : records_) {
        for (auto& [k, v] : r.extra.items()) {
            if (std::find(extra_keys.begin(), extra_keys.end(), k) == extra_keys.end())
                extra_keys.push_back(k);
        }
    }
    std::ostringstream s;
    s << "area,input,operation,variant,name,value,unit,median_s,runs,reference,reference_value,"
         "reference_median_s,ratio,min_s,reference_min_s";
    for (auto& k : extra_keys) s << "," << csv_field(k);
    s << "\n" << std::setprecision(9);
    for (const Record& r : records_) {
        s << csv_field(r.area) << "," << csv_field(r.input) << "," << csv_field(r.operation)
          << "," << csv_field(r.variant) << "," << csv_field(r.measured.name) << ","
          << r.measured.value << "," << r.measured.unit << "," << r.measured.timing.median_s
          << "," << r.measured.timing.runs << ",";
        if (r.reference) {
            s << csv_field(r.reference->name) << "," << r.reference->value << ","
              << r.reference->timing.median_s << "," << r.ratio().value_or(0);
        } else {
            s << ",,,";
        }
        s << "," << r.measured.timing.min_s << ",";
        if (r.reference) s << r.reference->timing.min_s;
        for (auto& k : extra_keys) {
            s << ",";
            if (r.extra.contains(k)) {
                const auto& v = r.extra[k];
                s << csv_field(v.is_string() ? v.get<std::string>() : v.dump());
            }
        }
        s << "\n";
    }
    std::string text = s.str();
    return write_file_atomic(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()),
                                             text.size()));
}

Measurement megapixels_per_second(const std::string& name, double megapixels, const Timing& t) {
    return {name, "MP/s", megapixels / t.median_s, t};
}

// ---- Codec measurements ------------------------------------------------------------------------

CoderPair byte_coder(std::function<Result<Bytes>(ConstImageView)> encode, DecodeFn decode) {
    auto kept = std::make_shared<Bytes>();
    CoderPair c;
    c.encode = [kept, encode = std::move(encode)](std::span<const ConstImageView> frames) -> Result<std::size_t> {
        if (frames.size() != 1)
            return make_error(ErrorKind::invalid_argument, "a still-image coder codes one frame");
        auto bytes = encode(frames[0]);
        if (!bytes) return bytes.error();
        *kept = std::move(*bytes);
        return kept->size();
    };
    c.decode = [kept, decode = std::move(decode)]() -> Result<std::vector<ConstImageView>> {
        auto view = decode(*kept);
        if (!view) return view.error();
        return std::vector<ConstImageView>{*view};
    };
    c.coded = [kept] { return std::span<const std::uint8_t>(*kept); };
    return c;
}

DecodeFn keep_image(std::function<Result<Image>(const Bytes&)> decode) {
    auto kept = std::make_shared<Image>();
    return [kept, decode = std::move(decode)](const Bytes& bytes) -> Result<ConstImageView> {
        auto image = decode(bytes);
        if (!image) return image.error();
        *kept = std::move(*image);
        return std::as_const(*kept).view();
    };
}

ConstImageView packed_like(const Bytes& pixels, ConstImageView like) {
    return ConstImageView(reinterpret_cast<const std::byte*>(pixels.data()), like.width(), like.height(),
                          like.channels(), like.type(), std::ptrdiff_t(like.row_bytes()), like.color_space());
}

DecodeFn into_buffer(std::function<bool(const Bytes&, Bytes&)> decode, ConstImageView like, std::string failure) {
    auto pixels = std::make_shared<Bytes>();
    return [pixels, like, decode = std::move(decode), failure](const Bytes& bytes) -> Result<ConstImageView> {
        if (!decode(bytes, *pixels)) return make_error(ErrorKind::corrupt_data, failure);
        if (pixels->size() != like.row_bytes() * std::size_t(like.height()))
            return make_error(ErrorKind::size_mismatch, failure + ": decoded size differs from the input");
        return packed_like(*pixels, like);
    };
}

Result<CodecMeasurement> measure_codec(std::span<const ConstImageView> frames, const CoderPair& coder,
                                       const CodecMeasureOptions& options) {
    if (frames.empty()) return make_error(ErrorKind::invalid_argument, "no frames to code");
    CodecMeasurement m;
    auto size = coder.encode(frames);
    if (!size) return size.error();
    m.bytes = *size;
    if (coder.coded) {
        const auto bytes = coder.coded();
        m.coded.assign(bytes.begin(), bytes.end());
    }
    auto decoded = coder.decode();
    if (!decoded) return decoded.error();
    if (decoded->size() != frames.size()) {
        return make_error(ErrorKind::corrupt_data, "decoded " + std::to_string(decoded->size()) + " frames of " +
                                                       std::to_string(frames.size()));
    }
    double pixels = 0, mse = 0, ssim_sum = 0, peak = 0;
    m.exact = true;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const ConstImageView in = frames[i], out = (*decoded)[i];
        auto st = error_stats(in, out);
        if (!st) return st.error();
        FrameFigures f{st->psnr_db, st->max_abs_error, st->mse, std::nullopt};
        if (options.ssim) {
            auto s = ssim(in, out);
            if (!s) return s.error();
            f.ssim = *s;
            ssim_sum += *s;
        }
        m.exact = m.exact && same_pixels(in, out);
        if (options.inspect) {
            if (Status s = options.inspect(i, in, out); !s) return s.error();
        }
        pixels += double(in.pixel_count());
        mse += st->mse;
        peak = st->peak;
        m.max_abs_error = std::max(m.max_abs_error, st->max_abs_error);
        m.frames.push_back(f);
    }
    m.bits_per_pixel = 8.0 * double(m.bytes) / pixels;
    m.psnr_db = frames.size() == 1 ? m.frames[0].psnr_db : psnr_from_mse(mse / double(frames.size()), peak);
    if (options.ssim && !frames.empty()) m.ssim = ssim_sum / double(frames.size());
    if (options.time_encode) m.encode = time_operation([&] { (void)coder.encode(frames); }, options.timing);
    if (options.time_decode && options.time_encode) m.decode = time_operation([&] { (void)coder.decode(); }, options.timing);
    return m;
}

Result<CodecMeasurement> measure_codec(ConstImageView input, const CoderPair& coder,
                                       const CodecMeasureOptions& options) {
    return measure_codec(std::span<const ConstImageView>(&input, 1), coder, options);
}

Result<std::pair<CodecMeasurement, CodecMeasurement>> measure_codec_pair(
    ConstImageView input, const CoderPair& a, const CodecMeasureOptions& a_options, const CoderPair& b,
    const CodecMeasureOptions& b_options) {
    CodecMeasureOptions ao = a_options, bo = b_options;
    ao.time_encode = bo.time_encode = false;
    auto ma = measure_codec(input, a, ao);
    if (!ma) return ma.error();
    auto mb = measure_codec(input, b, bo);
    if (!mb) return mb.error();
    const std::span<const ConstImageView> frames(&input, 1);
    const std::function<void()> encodes[] = {[&] { (void)a.encode(frames); },
                                             [&] { (void)b.encode(frames); }};
    const std::vector<Timing> te = time_interleaved(encodes, a_options.timing);
    ma->encode = te[0];
    mb->encode = te[1];
    if (a_options.time_decode || b_options.time_decode) {
        std::vector<std::function<void()>> decodes;
        if (a_options.time_decode) decodes.push_back([&] { (void)a.decode(); });
        if (b_options.time_decode) decodes.push_back([&] { (void)b.decode(); });
        const std::vector<Timing> td = time_interleaved(decodes, a_options.timing);
        std::size_t k = 0;
        if (a_options.time_decode) ma->decode = td[k++];
        if (b_options.time_decode) mb->decode = td[k++];
    }
    return std::pair{std::move(*ma), std::move(*mb)};
}

}  // namespace imgtool::bench
