// `sssval imgdiff REFERENCE.exr TEST.exr --out DIR`: error metrics and error maps of a test
// render against a reference render (compare/image/image_diff.h has the definitions), with gates.
// Two noisy images (issue 22 section 2): `--test-renders A.exr B.exr ...` instead of TEST.exr
// makes the test the mean of N renders with different seeds, its standard error from their
// spread (N - 1 dof); an sssval MC render's standard errors carry spp - 1 dof (its "method" and
// "spp" attributes), others --reference-dof / --test-dof; with any dof the z test is Welch's
// t-test. --require-agreement: exit 1 unless the per-value test and the region bias pass, each
// at alpha / 2 (false-failure rate <= alpha).
// --metric flip adds HDR-FLIP (docs/rendering.md#41-flip) at --ppd pixels per degree: its
// numbers in the metrics files and the summary, its map in errors.exr and a magma strip panel.
//
// Every input is checked (files, sizes, layers, crop, mask, finite values, option values)
// before DIR is touched; then DIR gets metrics.json, metrics.csv, errors.exr and one strip
// PNG per layer pair, each written atomically, and stdout one summary line. Exit 1 when a
// --max-* bound is exceeded (one line per bound on stderr), 2 for bad input.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/output.h"
#include "cli/parse.h"
#include "cli/subcommands.h"
#include "compare/image/image_diff.h"
#include "render/exr_io.h"

namespace sssval::cli {

namespace {

struct ImgdiffSettings {
    std::string reference, test, out = "imgdiff_out";
    std::string layers, mask, crop, eps, alpha, rel_range, exposure;
    std::string max_relmse, max_bias, max_p95, max_z3_fraction, reference_dof, test_dof;
    std::vector<std::string> halves, test_renders, metrics;
    std::string ppd;
    bool require_agreement = false;
};

// Adds the layers of two independent half estimates (e.g. two MC renders with different seeds)
// to the reference as "<aov>_half0" / "<aov>_half1", the layout DiffImages reads the noise
// floor from. An MC render has halves of its own (render/mc_renderer.h): the given ones
// replace them, and the half layers of the given files are not halves of halves.
void AddHalves(render::AovImage& reference, const std::vector<std::string>& paths) {
    const render::ExrFile a = render::ReadExr(paths[0]);
    const render::ExrFile b = render::ReadExr(paths[1]);
    for (const render::ExrFile* half : {&a, &b})
        if (half->image.Width() != reference.Width() || half->image.Height() != reference.Height())
            throw UsageError("--reference-halves: '" + paths[half == &a ? 0 : 1] +
                             "' is not the reference's size (" + std::to_string(reference.Width()) +
                             "x" + std::to_string(reference.Height()) + ")");
    const std::vector<render::AovLayer> layers = reference.Layers();
    auto is_half = [](const std::string& name) {
        return name.size() > 6 && (name.ends_with("_half0") || name.ends_with("_half1"));
    };
    for (const render::AovLayer& layer : layers) {
        if (is_half(layer.name)) continue;
        if (!a.image.HasLayer(layer.name) || !b.image.HasLayer(layer.name)) continue;
        int k = 0;
        for (const render::ExrFile* half : {&a, &b}) {
            const std::string name = layer.name + "_half" + std::to_string(k++);
            const render::AovLayer& source = half->image.Layer(layer.name);
            render::AovLayer& added = reference.HasLayer(name)
                                          ? reference.Layer(name)
                                          : reference.AddLayer(name, source.HasStdError());
            added.mean = source.mean;
            added.std_error = source.std_error;
        }
    }
}

std::optional<double> OptionalNumber(const char* option, const std::string& text) {
    if (text.empty()) return std::nullopt;
    return ParseNumber(option, text);
}

double PositiveNumber(const char* option, const std::string& text, double fallback) {
    if (text.empty()) return fallback;
    const double v = ParseNumber(option, text);
    if (!(v > 0)) throw UsageError(DescribeBadValue(option, text, "must be > 0"));
    return v;
}

std::optional<double> Bound(const char* option, const std::string& text) {
    const std::optional<double> v = OptionalNumber(option, text);
    if (v && *v < 0) throw UsageError(DescribeBadValue(option, text, "must be >= 0"));
    return v;
}

std::optional<double> Dof(const char* option, const std::string& text,
                          const render::ExrAttributes& attributes) {
    if (text.empty()) return McStandardErrorDof(attributes);
    const double v = ParseNumber(option, text);
    if (!(v > 0)) throw UsageError(DescribeBadValue(option, text, "must be > 0"));
    return v;
}

int RunImgdiff(const ImgdiffSettings& s) {
    if (s.test.empty() == s.test_renders.empty())
        throw UsageError(s.test.empty()
                             ? "give TEST.exr or --test-renders A.exr B.exr ..."
                             : "TEST.exr '" + s.test +
                                   "': give either TEST.exr or --test-renders, not both");
    ImageDiffOptions options;
    if (!s.layers.empty()) options.pairs = ParseImageLayerPairs(s.layers);
    if (!s.mask.empty()) options.mask = s.mask;
    if (!s.crop.empty()) options.crop = ParseCrop(s.crop);
    options.eps = PositiveNumber("--eps", s.eps, options.eps);
    if (!s.alpha.empty()) {
        options.alpha = ParseNumber("--alpha", s.alpha);
        if (!(options.alpha > 0 && options.alpha < 1))
            throw UsageError(DescribeBadValue("--alpha", s.alpha, "must be in (0, 1)"));
    }
    for (const std::string& m : s.metrics) {
        if (m != "flip")
            throw UsageError(DescribeBadValue("--metric", m,
                                              "unknown metric (the one there is: flip; the "
                                              "others are always computed)"));
        options.flip = true;
    }
    if (!s.ppd.empty() && !options.flip)
        throw UsageError(DescribeBadValue("--ppd", s.ppd, "only with --metric flip"));
    options.flip_ppd = PositiveNumber("--ppd", s.ppd, options.flip_ppd);
    options.region_alpha = options.alpha;
    if (s.require_agreement) options.alpha = options.region_alpha = 0.5 * options.alpha;
    ImageStripOptions strip;
    strip.rel_range = PositiveNumber("--rel-range", s.rel_range, strip.rel_range);
    strip.exposure = OptionalNumber("--exposure", s.exposure);
    ImageDiffGates gates;
    gates.max_relmse = Bound("--max-relmse", s.max_relmse);
    gates.max_bias_percent = Bound("--max-bias", s.max_bias);
    gates.max_p95 = Bound("--max-p95", s.max_p95);
    gates.max_z3_fraction = Bound("--max-z3-fraction", s.max_z3_fraction);

    // Inputs first: nothing is written when one is bad.
    render::ExrFile reference = render::ReadExr(s.reference);
    options.reference_dof = Dof("--reference-dof", s.reference_dof, reference.attributes);
    render::ExrFile test{render::AovImage(1, 1), {}};
    std::string test_name = s.test;
    if (s.test_renders.empty()) {
        test = render::ReadExr(s.test);
        options.test_dof = Dof("--test-dof", s.test_dof, test.attributes);
    } else {
        if (s.test_renders.size() < 2)
            throw UsageError("--test-renders: give two or more renders with different seeds");
        if (!s.test_dof.empty())
            throw UsageError(DescribeBadValue("--test-dof", s.test_dof,
                                              "not with --test-renders (its dof is N - 1)"));
        std::vector<render::ExrFile> files;
        for (const std::string& path : s.test_renders) files.push_back(render::ReadExr(path));
        std::vector<const render::AovImage*> images;
        for (const render::ExrFile& f : files) images.push_back(&f.image);
        test.image = MeanOfRenders(images, s.test_renders);
        options.test_dof = static_cast<double>(files.size() - 1);
        test_name = "mean of " + std::to_string(files.size()) + " renders: ";
        for (std::size_t k = 0; k < files.size(); ++k)
            test_name += (k ? ", " : "") + s.test_renders[k];
    }
    if (!s.halves.empty()) AddHalves(reference.image, s.halves);
    const ImageDiffResult result = DiffImages(reference.image, test.image, options);

    OutputDirectory out_dir("out", s.out);
    WriteImageDiffOutputs(s.out, result, strip, {s.reference, test_name});
    out_dir.Keep();
    std::printf("%s\n", ImageDiffSummaryLine(result).c_str());
    std::vector<std::string> failures = CheckImageDiffGates(result, gates);
    if (s.require_agreement)
        for (const std::string& f : NoiseAgreementFailures(result)) failures.push_back(f);
    for (const std::string& f : failures)
        std::fprintf(stderr, "sssval imgdiff: FAIL %s\n", f.c_str());
    return failures.empty() ? 0 : 1;
}

}  // namespace

Action AddImgdiffCommand(CLI::App& app) {
    auto s = std::make_shared<ImgdiffSettings>();
    CLI::App* sub = app.add_subcommand(
        "imgdiff", "Error metrics, error maps and gates of a test EXR against a reference EXR");
    sub->add_option("reference", s->reference, "Reference EXR (e.g. the MC render.exr)")
        ->required();
    sub->add_option("test", s->test, "Test EXR (e.g. a diffusion render.exr); or --test-renders");
    sub->add_option("--test-renders", s->test_renders,
                    "Instead of TEST.exr: two or more renders with different seeds; the test is "
                    "their mean, its standard error from their spread (N - 1 dof)")
        ->expected(2, 1 << 16);
    sub->add_option("--reference-dof", s->reference_dof,
                    "Degrees of freedom of the reference's standard errors [default: spp - 1 of "
                    "an sssval MC render, else exact]");
    sub->add_option("--test-dof", s->test_dof,
                    "Degrees of freedom of the test's standard errors [default: spp - 1 of an "
                    "sssval MC render, else exact]");
    sub->add_flag("--require-agreement", s->require_agreement,
                  "Gate: exit 1 unless the Sidak per-value test and the region bias pass (each "
                  "at alpha / 2)");
    sub->add_option("--out", s->out, "Output directory")->default_val("imgdiff_out");
    sub->add_option("--layers", s->layers,
                    "Layer pairs: 'beauty' or 'ref=test[+test...]', comma-separated; default: "
                    "every common layer that is an estimate in the reference");
    sub->add_option("--mask", s->mask, "Reference layer; pixels with a nonzero channel are in");
    sub->add_option("--crop", s->crop, "x0,y0,x1,y1 (pixels, half-open)");
    sub->add_option("--eps", s->eps, "eps of relmse, mape and relative errors [default 0.01]");
    sub->add_option("--alpha", s->alpha, "Per-image alpha of the Sidak z test [default 0.01]");
    sub->add_option("--rel-range", s->rel_range,
                    "Signed relative error colour range, fraction [default 0.5 = +-50 %]");
    sub->add_option("--exposure", s->exposure,
                    "Strip exposure in stops for reference and test [default: -log2 of the "
                    "reference's 99th percentile]");
    sub->add_option("--reference-halves", s->halves,
                    "Two independent half estimates of the reference (A.exr B.exr, e.g. MC "
                    "renders with other seeds): the reference's noise floor (an MC render has "
                    "halves of its own, <aov>_half0/1: these replace them)")
        ->expected(2);
    sub->add_option("--metric", s->metrics,
                    "Extra metric: 'flip' (HDR-FLIP of each pair's RGB, NVIDIA's perceptual "
                    "difference; the other metrics are always computed)");
    sub->add_option("--ppd", s->ppd,
                    "FLIP: pixels per degree of the viewing setup [default 67.02: 0.7 m from a "
                    "0.7 m wide 3840-pixel monitor]");
    sub->add_option("--max-relmse", s->max_relmse, "Gate: rgb relmse bound (exit 1 above)");
    sub->add_option("--max-bias", s->max_bias, "Gate: |bias| bound in percent");
    sub->add_option("--max-p95", s->max_p95, "Gate: p95 of |relative error| bound (fraction)");
    sub->add_option("--max-z3-fraction", s->max_z3_fraction, "Gate: fraction of |z| > 3 bound");
    return [s]() { return RunImgdiff(*s); };
}

}  // namespace sssval::cli
