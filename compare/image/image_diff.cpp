#include "compare/image/image_diff.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "compare/student_t.h"
#include "core/errors.h"
#include "core/quadrature.h"

namespace sssval {

namespace {

using render::AovImage;
using render::AovLayer;

// Rec.709 / sRGB luminance weights of linear R, G, B (ITU-R BT.709-6, item 3.3).
constexpr double kLuminance[3] = {0.2126, 0.7152, 0.0722};
constexpr const char* kChannelNames[3] = {"R", "G", "B"};

bool EndsWith(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::vector<std::string> Split(std::string_view s, char sep) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = s.find(sep, start);
        parts.emplace_back(s.substr(start, end == std::string_view::npos ? end : end - start));
        if (end == std::string_view::npos) break;
        start = end + 1;
    }
    return parts;
}

bool IsHalfLayer(std::string_view name) {
    return EndsWith(name, "_half0") || EndsWith(name, "_half1");
}

std::string LayerList(const AovImage& image) {
    std::string names;
    for (const AovLayer& l : image.Layers()) names += (names.empty() ? "" : ", ") + l.name;
    return names.empty() ? "none" : names;
}

const AovLayer& FindLayer(const AovImage& image, const char* which, const std::string& name) {
    if (!image.HasLayer(name))
        throw BadInput(std::string(which) + ": no layer '" + name +
                       "' (layers: " + LayerList(image) + ")");
    return image.Layer(name);
}

// One compared value: reference r, test t and their standard errors (0 when none).
struct Sample {
    double r, t, sr, st;
};

// The values of one layer (or a sum of layers) over the crop, 3 per pixel.
struct CropValues {
    std::vector<double> mean, std_error;  // std_error all 0 without standard errors
    bool has_std_error = false;
};

// Checks that every value of a layer inside the crop is finite (and its standard errors are
// not negative), naming the first bad one.
void CheckFinite(const AovImage& image, const AovLayer& layer, const char* which,
                 const PixelRect& crop) {
    auto check = [&](const std::vector<float>& v, const std::string& name, bool std_error) {
        for (int y = crop.y0; y < crop.y1; ++y)
            for (int x = crop.x0; x < crop.x1; ++x)
                for (int c = 0; c < 3; ++c) {
                    const float value = v[image.Index(x, y, c)];
                    if (std::isfinite(value) && !(std_error && value < 0)) continue;
                    const std::string what = std::isnan(value)   ? "nan"
                                             : std::isinf(value) ? "inf"
                                                                 : "negative";
                    throw BadInput(std::string(which) + ": layer '" + name + "' pixel (" +
                                   std::to_string(x) + ", " + std::to_string(y) + ") channel " +
                                   kChannelNames[c] + " is " +
                                   (std::isfinite(value) ? what : "not finite (" + what + ")"));
                }
    };
    check(layer.mean, layer.name, false);
    if (layer.HasStdError()) check(layer.std_error, layer.name + "_stderr", true);
}

// Values of the named layers summed over the crop; standard errors add in quadrature
// (independent estimators).
CropValues Extract(const AovImage& image, const std::vector<const AovLayer*>& layers,
                   const PixelRect& crop) {
    CropValues out;
    const std::size_t n = static_cast<std::size_t>(crop.Width()) * crop.Height() * 3;
    out.mean.assign(n, 0.0);
    std::vector<double> variance(n, 0.0);
    for (const AovLayer* layer : layers) {
        out.has_std_error = out.has_std_error || layer->HasStdError();
        std::size_t k = 0;
        for (int y = crop.y0; y < crop.y1; ++y)
            for (int x = crop.x0; x < crop.x1; ++x)
                for (int c = 0; c < 3; ++c, ++k) {
                    const std::size_t i = image.Index(x, y, c);
                    out.mean[k] += layer->mean[i];
                    if (layer->HasStdError()) {
                        const double s = layer->std_error[i];
                        variance[k] += s * s;
                    }
                }
    }
    out.std_error.resize(n);
    for (std::size_t k = 0; k < n; ++k) out.std_error[k] = std::sqrt(variance[k]);
    return out;
}

// z_c with P(|Z| > z_c) = alpha_p for a standard normal Z: erfc(z_c / sqrt 2) = alpha_p,
// solved by bisection on the monotone erfc (double precision to the last bits; no
// approximate inverse).
double TwoSidedNormalQuantile(double alpha_p) {
    if (!(alpha_p > 0)) return std::numeric_limits<double>::infinity();
    double lo = 0.0, hi = 40.0;  // erfc(40 / sqrt 2) ~ 4e-350 underflows: below any alpha_p
    for (int i = 0; i < 200 && hi - lo > 0; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (std::erfc(mid / std::sqrt(2.0)) > alpha_p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// Nearest-rank percentile of sorted values: rank ceil(p n / 100), 1-based.
double NearestRank(const std::vector<double>& sorted, int percent) {
    if (sorted.empty()) return 0.0;
    const std::size_t n = sorted.size();
    std::size_t rank = (static_cast<std::size_t>(percent) * n + 99) / 100;
    rank = std::clamp<std::size_t>(rank, 1, n);
    return sorted[rank - 1];
}

ErrorMetrics ComputeMetrics(const std::vector<Sample>& samples, bool has_z,
                            const ImageDiffOptions& options) {
    ErrorMetrics m;
    m.values = samples.size();
    const double eps = options.eps;
    CompensatedSum sum_r, sum_t, abs, sq, relmse, mrse, smape, mape;
    std::vector<double> rel(samples.size());
    ZTestResult z;
    z.alpha = options.alpha;
    std::vector<double> abs_z, dof;  // dof per value with a z, for Welch's test only
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double nu_r = options.reference_dof.value_or(kInf);
    const double nu_t = options.test_dof.value_or(kInf);
    const bool welch = std::isfinite(nu_r) || std::isfinite(nu_t);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        const double d = s.t - s.r;
        sum_r.Add(s.r);
        sum_t.Add(s.t);
        abs.Add(std::abs(d));
        sq.Add(d * d);
        relmse.Add(d * d / (s.r * s.r + eps));
        mrse.Add(d * d / ((s.r + 0.01) * (s.r + 0.01)));
        smape.Add(std::abs(d) / (std::abs(s.t) + std::abs(s.r) + 0.01));
        mape.Add(std::abs(d) / (std::abs(s.r) + eps));
        rel[i] = std::abs(d) / (std::abs(s.r) + eps);
        if (!has_z) continue;
        const double sigma = std::hypot(s.sr, s.st);
        if (sigma > 0) {
            abs_z.push_back(std::abs(d) / sigma);
            // The conservative dof of the Behrens-Fisher problem: the smaller of the sides'
            // (those with a standard error here); not Welch-Satterthwaite (see the header).
            if (welch) dof.push_back(std::min(s.sr > 0 ? nu_r : kInf, s.st > 0 ? nu_t : kInf));
        } else {
            ++(d == 0 ? z.undefined_equal : z.undefined_differ);
        }
    }
    if (m.values == 0) {
        if (has_z) m.z = z;
        return m;
    }
    const double n = static_cast<double>(m.values);
    m.mean_reference = sum_r.Value() / n;
    m.mean_test = sum_t.Value() / n;
    if (m.mean_reference != 0)
        m.bias_percent = 100.0 * (m.mean_test - m.mean_reference) / m.mean_reference;
    m.mae = abs.Value() / n;
    m.rmse = std::sqrt(sq.Value() / n);
    m.relmse = relmse.Value() / n;
    m.mrse = mrse.Value() / n;
    m.smape = smape.Value() / n;
    m.mape = mape.Value() / n;
    std::sort(rel.begin(), rel.end());
    m.p50 = NearestRank(rel, 50);
    m.p95 = NearestRank(rel, 95);
    m.p99 = NearestRank(rel, 99);
    m.max = rel.back();
    if (has_z) {
        z.values = abs_z.size();
        if (z.values > 0) {
            const double nz = static_cast<double>(z.values);
            // 1 - (1 - alpha)^(1/N) without cancellation: -expm1(log1p(-alpha) / N).
            z.alpha_per_value = -std::expm1(std::log1p(-options.alpha) / nz);
            z.z_threshold = TwoSidedNormalQuantile(z.alpha_per_value);
            std::size_t above3 = 0;
            for (std::size_t i = 0; i < abs_z.size(); ++i) {
                const double a = abs_z[i];
                above3 += a > 3.0 ? 1 : 0;
                // Welch: the value's Student-t p-value at its own dof against alpha_p.
                const bool accept =
                    welch ? StudentTTwoSidedP(a, dof[i]) >= z.alpha_per_value : a <= z.z_threshold;
                z.accepted += accept ? 1 : 0;
                z.max_abs_z = std::max(z.max_abs_z, a);
            }
            if (welch) {
                const double min_dof = *std::min_element(dof.begin(), dof.end());
                z.welch_min_dof = min_dof;
                z.welch_max_threshold = StudentTTwoSidedQuantile(z.alpha_per_value, min_dof);
            }
            z.fraction_above_3 = static_cast<double>(above3) / nz;
            z.accepted_fraction = static_cast<double>(z.accepted) / nz;
            z.passed = z.accepted_fraction >= options.min_accepted_fraction;
            z.none_beyond_threshold = z.accepted == z.values;
        }
        m.z = z;
    }
    return m;
}

// The samples of one channel ("r", "g", "b", "y", "rgb") over the given crop pixels.
std::vector<Sample> ChannelSamples(const CropValues& ref, const CropValues& test,
                                   const std::vector<std::size_t>& pixels, int channel) {
    std::vector<Sample> out;
    out.reserve(pixels.size() * (channel == 4 ? 3 : 1));
    for (std::size_t p : pixels) {
        const std::size_t k = 3 * p;
        if (channel < 3) {
            out.push_back({ref.mean[k + channel], test.mean[k + channel],
                           ref.std_error[k + channel], test.std_error[k + channel]});
        } else if (channel == 3) {
            Sample s{0, 0, 0, 0};
            for (int c = 0; c < 3; ++c) {
                s.r += kLuminance[c] * ref.mean[k + c];
                s.t += kLuminance[c] * test.mean[k + c];
                // Fully correlated channels: s_Y = sum w_c s_c (an upper bound).
                s.sr += kLuminance[c] * ref.std_error[k + c];
                s.st += kLuminance[c] * test.std_error[k + c];
            }
            out.push_back(s);
        } else {
            for (int c = 0; c < 3; ++c)
                out.push_back({ref.mean[k + c], test.mean[k + c], ref.std_error[k + c],
                               test.std_error[k + c]});
        }
    }
    return out;
}

// One region's sums: A, B and the per-pixel variance terms of A and B.
RegionBias MeasureRegion(const std::string& name, const CropValues& ref, const CropValues& test,
                         const std::vector<std::size_t>& pixels, double nu_r, double nu_t) {
    RegionBias region;
    region.region = name;
    region.pixels = pixels.size();
    double a = 0.0, b = 0.0;
    std::vector<double> var_a, var_b;  // per pixel: (sum_c s_t)^2, (sum_c s_r)^2
    for (std::size_t p : pixels) {
        double sa = 0.0, sb = 0.0;
        for (int c = 0; c < 3; ++c) {
            a += test.mean[3 * p + c];
            b += ref.mean[3 * p + c];
            sa += test.std_error[3 * p + c];
            sb += ref.std_error[3 * p + c];
        }
        var_a.push_back(sa * sa);
        var_b.push_back(sb * sb);
    }
    if (pixels.empty()) return region;
    const double values = 3.0 * static_cast<double>(pixels.size());
    region.mean_reference = b / values;
    region.mean_test = a / values;
    if (b == 0) return region;
    region.bias = a / b - 1.0;
    // se^2 = Var A / B^2 + (A / B)^2 Var B / B^2: terms u_p = var_a_p / B^2 (dof nu_t) and
    // w_p = (A / B)^2 var_b_p / B^2 (dof nu_r); Welch-Satterthwaite over all of them, in
    // shares of the total (scale-free).
    const double ratio2 = (a / b) * (a / b);
    double total = 0.0;
    for (std::size_t i = 0; i < var_a.size(); ++i) total += var_a[i] + ratio2 * var_b[i];
    region.std_error = std::sqrt(total) / std::abs(b);
    double denominator = 0.0;
    if (total > 0)
        for (std::size_t i = 0; i < var_a.size(); ++i) {
            const double u = var_a[i] / total, w = ratio2 * var_b[i] / total;
            if (std::isfinite(nu_t)) denominator += u * u / nu_t;
            if (std::isfinite(nu_r)) denominator += w * w / nu_r;
        }
    region.dof = denominator > 0 ? 1.0 / denominator : std::numeric_limits<double>::infinity();
    region.tested = pixels.size() >= kMinRegionPixels && region.std_error > 0 &&
                    std::isfinite(region.std_error);
    return region;
}

// The region-bias test of a pair over the crop: the object (mask pixels, or all), with a mask
// its edge band and interior, and every row with a pixel of the object; Sidak over the tested.
RegionBiasTest RegionBiasOf(const CropValues& ref, const CropValues& test, int width, int height,
                            const std::vector<char>* mask, const ImageDiffOptions& options) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double nu_r = options.reference_dof.value_or(kInf);
    const double nu_t = options.test_dof.value_or(kInf);
    const std::size_t n = static_cast<std::size_t>(width) * height;
    std::vector<char> object = mask ? *mask : std::vector<char>(n, 1);
    std::vector<std::size_t> all, edge_pixels, interior_pixels;
    std::vector<char> edge;
    if (mask) edge = EdgeBand(*mask, width, height);
    for (std::size_t p = 0; p < n; ++p) {
        if (!object[p]) continue;
        all.push_back(p);
        if (mask) (edge[p] ? edge_pixels : interior_pixels).push_back(p);
    }
    RegionBiasTest result;
    result.alpha = options.region_alpha;
    result.regions.push_back(MeasureRegion(mask ? "mask" : "all", ref, test, all, nu_r, nu_t));
    if (mask) {
        result.regions.push_back(MeasureRegion("edge", ref, test, edge_pixels, nu_r, nu_t));
        result.regions.push_back(MeasureRegion("interior", ref, test, interior_pixels, nu_r, nu_t));
    }
    for (int y = 0; y < height; ++y) {
        std::vector<std::size_t> row;
        for (int x = 0; x < width; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * width + x;
            if (object[p]) row.push_back(p);
        }
        if (!row.empty())
            result.regions.push_back(
                MeasureRegion("row_" + std::to_string(y), ref, test, row, nu_r, nu_t));
    }
    for (const RegionBias& r : result.regions) result.tested += r.tested ? 1 : 0;
    if (result.tested == 0) return result;
    result.alpha_per_region =
        -std::expm1(std::log1p(-options.region_alpha) / static_cast<double>(result.tested));
    constexpr double kZ90 = 1.2815515655446004;  // Phi^-1(0.9)
    for (RegionBias& r : result.regions) {
        if (!r.tested) continue;
        r.threshold = StudentTTwoSidedQuantile(result.alpha_per_region, r.dof);
        r.rejected = std::abs(*r.bias) > r.threshold * r.std_error;
        r.detectable_bias = (r.threshold + kZ90) * r.std_error;
        result.rejected += r.rejected ? 1 : 0;
    }
    result.passed = result.rejected == 0;
    return result;
}

float ToFiniteFloat(double v) {
    constexpr double kMax = std::numeric_limits<float>::max();
    return static_cast<float>(std::clamp(v, -kMax, kMax));
}

void CheckOptions(const ImageDiffOptions& o) {
    auto text = [](double v) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.17g", v);
        return std::string(buffer);
    };
    if (!(std::isfinite(o.eps) && o.eps > 0))
        throw BadParameter("eps", "'" + text(o.eps) + "': must be a finite number > 0");
    if (!(o.alpha > 0 && o.alpha < 1))
        throw BadParameter("alpha", "'" + text(o.alpha) + "': must be in (0, 1)");
    if (!(o.min_accepted_fraction > 0 && o.min_accepted_fraction <= 1))
        throw BadInput("minimum accepted fraction '" + text(o.min_accepted_fraction) +
                       "': must be in (0, 1]");
    if (!(o.region_alpha > 0 && o.region_alpha < 1))
        throw BadInput("region alpha '" + text(o.region_alpha) + "': must be in (0, 1)");
    for (const auto& [dof, option] :
         {std::pair{o.reference_dof, "reference-dof"}, {o.test_dof, "test-dof"}})
        if (dof && !(*dof > 0)) throw BadParameter(option, "'" + text(*dof) + "': must be > 0");
    if (!(std::isfinite(o.flip_ppd) && o.flip_ppd > 0))
        throw BadParameter("ppd", "'" + text(o.flip_ppd) + "': must be a finite number > 0");
}

// HDR-FLIP of a pair's crop values (docs/rendering.md#41-flip): sssval's images are linear
// and unbounded, so HDR-FLIP, with the exposures from the reference; rows on every core (the
// map does not depend on the thread count).
PairFlip FlipOfPair(const std::vector<double>& reference, const std::vector<double>& test,
                    int width, int height, const std::vector<std::size_t>& all_pixels,
                    const std::vector<std::size_t>* mask_pixels, double ppd) {
    const HdrFlipResult hdr = HdrFlip(reference, test, width, height, ppd, 0);
    PairFlip f;
    f.exposures = hdr.exposures;
    f.all = FlipStatistics(hdr.error, all_pixels);
    if (mask_pixels != nullptr) f.in_mask = FlipStatistics(hdr.error, *mask_pixels);
    f.map.assign(hdr.error.begin(), hdr.error.end());
    f.exposure_map.assign(hdr.exposure.begin(), hdr.exposure.end());
    return f;
}

std::vector<ImageLayerPair> DefaultPairs(const AovImage& reference, const AovImage& test) {
    std::vector<ImageLayerPair> common, estimates;
    for (const AovLayer& l : reference.Layers()) {
        if (IsHalfLayer(l.name) || !test.HasLayer(l.name)) continue;
        common.push_back({l.name, {l.name}});
        if (l.HasStdError()) estimates.push_back({l.name, {l.name}});
    }
    if (!estimates.empty()) return estimates;
    if (common.empty())
        throw BadInput("reference and test have no layer in common (reference: " +
                       LayerList(reference) + "; test: " + LayerList(test) + ")");
    return common;
}

}  // namespace

void CheckLayerFinite(const AovImage& image, const std::string& layer, const std::string& who) {
    CheckFinite(image, FindLayer(image, who.c_str(), layer), who.c_str(),
                {0, 0, image.Width(), image.Height()});
}

AovImage MeanOfRenders(const std::vector<const AovImage*>& renders,
                       const std::vector<std::string>& names) {
    if (renders.size() < 2 || names.size() != renders.size())
        throw BadInput("the mean of renders needs two or more renders with different seeds");
    const AovImage& first = *renders[0];
    for (std::size_t k = 1; k < renders.size(); ++k)
        if (renders[k]->Width() != first.Width() || renders[k]->Height() != first.Height())
            throw BadInput(names[k] + ": " + std::to_string(renders[k]->Width()) + "x" +
                           std::to_string(renders[k]->Height()) + ", not the size of " + names[0] +
                           " (" + std::to_string(first.Width()) + "x" +
                           std::to_string(first.Height()) + ")");
    AovImage out(first.Width(), first.Height());
    const double n = static_cast<double>(renders.size());
    for (const AovLayer& layer : first.Layers()) {
        if (!std::all_of(renders.begin(), renders.end(),
                         [&](const AovImage* r) { return r->HasLayer(layer.name); }))
            continue;
        for (std::size_t k = 0; k < renders.size(); ++k)
            CheckLayerFinite(*renders[k], layer.name, names[k]);
        std::vector<const AovLayer*> sources;
        for (const AovImage* r : renders) sources.push_back(&r->Layer(layer.name));
        AovLayer& mean = out.AddLayer(layer.name, true);
        for (std::size_t i = 0; i < mean.mean.size(); ++i) {
            double sum = 0.0;
            for (const AovLayer* l : sources) sum += l->mean[i];
            const double m = sum / n;
            double squares = 0.0;
            for (const AovLayer* l : sources) {
                const double d = l->mean[i] - m;
                squares += d * d;
            }
            mean.mean[i] = static_cast<float>(m);
            mean.std_error[i] = static_cast<float>(std::sqrt(squares / (n * (n - 1.0))));
        }
    }
    if (out.Layers().empty())
        throw BadInput(names[0] + " and the other renders have no layer in common");
    return out;
}

std::vector<char> EdgeBand(const std::vector<char>& mask, int width, int height) {
    std::vector<char> edge(mask.size(), 0);
    const int k = kEdgeBandPixels;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * width + x;
            if (!mask[p]) continue;
            for (int dy = -k; dy <= k && !edge[p]; ++dy)
                for (int dx = -k; dx <= k; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
                    if (!mask[static_cast<std::size_t>(yy) * width + xx]) {
                        edge[p] = 1;
                        break;
                    }
                }
        }
    return edge;
}

std::optional<double> McStandardErrorDof(const render::ExrAttributes& attributes) {
    const auto method = attributes.find("method"), spp = attributes.find("spp");
    if (method == attributes.end() || method->second != "mc" || spp == attributes.end())
        return std::nullopt;
    const std::string& text = spp->second;
    if (text.empty() || text.size() > 18 ||
        !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return std::nullopt;
    const double n = std::stod(text);
    if (n < 2) return std::nullopt;
    return n - 1.0;
}

std::string ImageLayerPair::Label() const {
    if (test.size() == 1 && test[0] == reference) return reference;
    std::string label = reference + "=";
    for (std::size_t i = 0; i < test.size(); ++i) label += (i ? "+" : "") + test[i];
    return label;
}

std::string PairFileName(const ImageLayerPair& pair) {
    if (pair.test.size() == 1 && pair.test[0] == pair.reference) return pair.reference;
    std::string name = pair.reference + "_vs";
    for (const std::string& t : pair.test) name += "_" + t;
    return name;
}

std::vector<ImageLayerPair> ParseImageLayerPairs(std::string_view text) {
    const std::string whole = "'" + std::string(text) + "': ";
    auto check_name = [&](const std::string& name) {
        if (!render::IsValidLayerName(name))
            throw BadParameter(
                "layers",
                whole + "'" + name + "' is not a layer name ([a-z0-9_]+, not ending in _stderr)");
        return name;
    };
    if (text.empty()) throw BadParameter("layers", whole + "empty list");
    std::vector<ImageLayerPair> pairs;
    for (const std::string& item : Split(text, ',')) {
        if (item.empty()) throw BadParameter("layers", whole + "empty element");
        const std::size_t eq = item.find('=');
        ImageLayerPair pair;
        if (eq == std::string::npos) {
            pair.reference = check_name(item);
            pair.test = {pair.reference};
        } else {
            pair.reference = check_name(item.substr(0, eq));
            for (const std::string& t : Split(std::string_view(item).substr(eq + 1), '+'))
                pair.test.push_back(check_name(t));
        }
        for (const ImageLayerPair& other : pairs)
            if (PairFileName(other) == PairFileName(pair))
                throw BadParameter("layers", whole + "'" + item + "' given twice");
        pairs.push_back(std::move(pair));
    }
    return pairs;
}

PixelRect ParseCrop(std::string_view text) {
    const std::string whole = "'" + std::string(text) + "': ";
    const std::vector<std::string> parts = Split(text, ',');
    if (parts.size() != 4) throw BadParameter("crop", whole + "expected x0,y0,x1,y1");
    int v[4];
    for (int i = 0; i < 4; ++i) {
        const std::string& part = parts[static_cast<std::size_t>(i)];
        if (part.empty() || part.size() > 6 ||
            !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
            throw BadParameter("crop", whole + "expected four non-negative integers x0,y0,x1,y1");
        v[i] = std::stoi(part);
    }
    const PixelRect rect{v[0], v[1], v[2], v[3]};
    if (rect.x1 <= rect.x0 || rect.y1 <= rect.y0)
        throw BadParameter("crop", whole + "empty (need x0 < x1 and y0 < y1)");
    return rect;
}

ImageDiffResult DiffImages(const AovImage& reference, const AovImage& test,
                           const ImageDiffOptions& options) {
    CheckOptions(options);
    if (reference.Width() != test.Width() || reference.Height() != test.Height())
        throw BadInput("reference and test differ in size (" + std::to_string(reference.Width()) +
                       "x" + std::to_string(reference.Height()) + " and " +
                       std::to_string(test.Width()) + "x" + std::to_string(test.Height()) + ")");
    ImageDiffResult result;
    result.options = options;
    PixelRect crop{0, 0, reference.Width(), reference.Height()};
    if (options.crop) {
        const PixelRect& c = *options.crop;
        if (c.x0 < 0 || c.y0 < 0 || c.x1 > crop.x1 || c.y1 > crop.y1 || c.x1 <= c.x0 ||
            c.y1 <= c.y0)
            throw BadParameter("crop", "'" + std::to_string(c.x0) + "," + std::to_string(c.y0) +
                                           "," + std::to_string(c.x1) + "," + std::to_string(c.y1) +
                                           "': outside the " + std::to_string(crop.x1) + "x" +
                                           std::to_string(crop.y1) + " image or empty");
        crop = c;
    }
    result.options.crop = crop;
    result.width = crop.Width();
    result.height = crop.Height();
    if (result.options.pairs.empty()) result.options.pairs = DefaultPairs(reference, test);

    // Check every input before computing anything (and before any output exists).
    struct Resolved {
        const AovLayer* ref;
        std::vector<const AovLayer*> test;
        const AovLayer* half0 = nullptr;
        const AovLayer* half1 = nullptr;
    };
    std::vector<Resolved> resolved;
    for (const ImageLayerPair& pair : result.options.pairs) {
        Resolved r{&FindLayer(reference, "reference", pair.reference), {}};
        CheckFinite(reference, *r.ref, "reference", crop);
        for (const std::string& t : pair.test) {
            r.test.push_back(&FindLayer(test, "test", t));
            CheckFinite(test, *r.test.back(), "test", crop);
        }
        const std::string h0 = pair.reference + "_half0", h1 = pair.reference + "_half1";
        if (reference.HasLayer(h0) && reference.HasLayer(h1)) {
            r.half0 = &reference.Layer(h0);
            r.half1 = &reference.Layer(h1);
            CheckFinite(reference, *r.half0, "reference", crop);
            CheckFinite(reference, *r.half1, "reference", crop);
        }
        resolved.push_back(std::move(r));
    }
    const AovLayer* mask = nullptr;
    if (options.mask) {
        if (!reference.HasLayer(*options.mask))
            throw BadParameter("mask", "'" + *options.mask +
                                           "': the reference has no such layer (layers: " +
                                           LayerList(reference) + ")");
        mask = &reference.Layer(*options.mask);
        CheckFinite(reference, *mask, "reference", crop);
    }

    std::vector<std::size_t> all_pixels, mask_pixels;
    std::size_t p = 0;
    for (int y = crop.y0; y < crop.y1; ++y)
        for (int x = crop.x0; x < crop.x1; ++x, ++p) {
            all_pixels.push_back(p);
            if (mask == nullptr) continue;
            const std::size_t i = reference.Index(x, y, 0);
            if (mask->mean[i] != 0 || mask->mean[i + 1] != 0 || mask->mean[i + 2] != 0)
                mask_pixels.push_back(p);
        }
    result.mask_pixels = mask_pixels.size();
    std::vector<char> in_mask;  // per crop pixel, for the regions
    if (mask != nullptr) {
        in_mask.assign(all_pixels.size(), 0);
        for (std::size_t q : mask_pixels) in_mask[q] = 1;
    }

    for (std::size_t k = 0; k < resolved.size(); ++k) {
        const Resolved& r = resolved[k];
        PairDiff diff;
        diff.pair = result.options.pairs[k];
        const CropValues ref = Extract(reference, {r.ref}, crop);
        const CropValues tst = Extract(test, r.test, crop);
        diff.has_z = ref.has_std_error || tst.has_std_error;
        diff.has_noise_floor = r.half0 != nullptr;
        CropValues h0, h1;
        if (diff.has_noise_floor) {
            h0 = Extract(reference, {r.half0}, crop);
            h1 = Extract(reference, {r.half1}, crop);
        }
        const bool floor_z = h0.has_std_error || h1.has_std_error;
        ImageDiffOptions floor_options = options;  // the halves: their own errors, taken as exact
        floor_options.reference_dof.reset();
        floor_options.test_dof.reset();
        for (int c = 0; c < 5; ++c) {
            ChannelDiff cd;
            cd.channel = kImageDiffChannels[c];
            cd.all = ComputeMetrics(ChannelSamples(ref, tst, all_pixels, c), diff.has_z, options);
            if (mask != nullptr)
                cd.in_mask =
                    ComputeMetrics(ChannelSamples(ref, tst, mask_pixels, c), diff.has_z, options);
            if (diff.has_noise_floor) {
                cd.noise_floor_all =
                    ComputeMetrics(ChannelSamples(h0, h1, all_pixels, c), floor_z, floor_options);
                if (mask != nullptr)
                    cd.noise_floor_in_mask = ComputeMetrics(ChannelSamples(h0, h1, mask_pixels, c),
                                                            floor_z, floor_options);
            }
            diff.channels.push_back(std::move(cd));
        }
        diff.region_bias = RegionBiasOf(ref, tst, result.width, result.height,
                                        mask != nullptr ? &in_mask : nullptr, options);
        const std::size_t n = ref.mean.size();
        diff.reference.resize(n);
        diff.test.resize(n);
        diff.abs_error.resize(n);
        diff.rel_error.resize(n);
        diff.signed_rel_error.resize(n);
        if (diff.has_z) {
            diff.z.assign(n, 0.0f);
            diff.z_defined.assign(n, 0.0f);
        }
        for (std::size_t i = 0; i < n; ++i) {
            const double d = tst.mean[i] - ref.mean[i];
            const double denominator = std::abs(ref.mean[i]) + options.eps;
            diff.reference[i] = static_cast<float>(ref.mean[i]);
            diff.test[i] = ToFiniteFloat(tst.mean[i]);
            diff.abs_error[i] = ToFiniteFloat(std::abs(d));
            diff.rel_error[i] = ToFiniteFloat(std::abs(d) / denominator);
            diff.signed_rel_error[i] = ToFiniteFloat(d / denominator);
            if (!diff.has_z) continue;
            const double sigma = std::hypot(ref.std_error[i], tst.std_error[i]);
            if (sigma > 0) {
                diff.z[i] = ToFiniteFloat(d / sigma);
                diff.z_defined[i] = 1.0f;
            }
        }
        const std::size_t pixels = n / 3;
        diff.luminance_signed_rel.resize(pixels);
        if (diff.has_z) {
            diff.luminance_z.assign(pixels, 0.0f);
            diff.luminance_z_defined.assign(pixels, 0.0f);
        }
        const std::vector<Sample> luminance = ChannelSamples(ref, tst, all_pixels, 3);
        for (std::size_t i = 0; i < pixels; ++i) {
            const Sample& s = luminance[i];
            diff.luminance_signed_rel[i] =
                ToFiniteFloat((s.t - s.r) / (std::abs(s.r) + options.eps));
            const double sigma = std::hypot(s.sr, s.st);
            if (diff.has_z && sigma > 0) {
                diff.luminance_z[i] = ToFiniteFloat((s.t - s.r) / sigma);
                diff.luminance_z_defined[i] = 1.0f;
            }
        }
        if (options.flip)
            diff.flip = FlipOfPair(ref.mean, tst.mean, result.width, result.height, all_pixels,
                                   mask != nullptr ? &mask_pixels : nullptr, options.flip_ppd);
        result.pairs.push_back(std::move(diff));
    }
    return result;
}

}  // namespace sssval
