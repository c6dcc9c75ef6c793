// Gates and the one-line summary of an image comparison (compare/image/image_diff.h): both read
// each pair's "rgb" metrics over the mask when there is one, else over all pixels.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "compare/image/image_diff.h"

namespace sssval {

namespace {

std::string Format(double v, const char* format = "%.4g") {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, v);
    return buffer;
}

const ChannelDiff& Pooled(const PairDiff& p) {
    return p.channels.back();
}  // "rgb"

const ErrorMetrics& GatedMetrics(const PairDiff& p) {
    const ChannelDiff& c = Pooled(p);
    return c.in_mask ? *c.in_mask : c.all;
}

}  // namespace

std::vector<std::string> CheckImageDiffGates(const ImageDiffResult& result,
                                             const ImageDiffGates& gates) {
    std::vector<std::string> failures;
    const std::string region = result.options.mask ? " (rgb, in mask)" : " (rgb, all pixels)";
    for (const PairDiff& p : result.pairs) {
        const ErrorMetrics& m = GatedMetrics(p);
        const std::string who = p.pair.Label() + region + ": ";
        if (m.values == 0) {
            // A metric over no value is undefined, and an undefined metric passes no bound.
            for (const auto& [bound, option] : {std::pair{gates.max_relmse, "--max-relmse"},
                                                {gates.max_bias_percent, "--max-bias"},
                                                {gates.max_p95, "--max-p95"},
                                                {gates.max_z3_fraction, "--max-z3-fraction"}})
                if (bound)
                    failures.push_back(who + "0 pixels (empty mask): every metric is undefined, " +
                                       option + " " + Format(*bound));
            continue;
        }
        if (gates.max_relmse && m.relmse > *gates.max_relmse)
            failures.push_back(who + "relmse " + Format(m.relmse) + " (eps " +
                               Format(result.options.eps) + ") > --max-relmse " +
                               Format(*gates.max_relmse));
        if (gates.max_bias_percent) {
            if (!m.bias_percent)
                failures.push_back(who + "bias undefined (mean reference 0), --max-bias " +
                                   Format(*gates.max_bias_percent));
            else if (std::abs(*m.bias_percent) > *gates.max_bias_percent)
                failures.push_back(who + "|bias| " + Format(std::abs(*m.bias_percent)) +
                                   " % > --max-bias " + Format(*gates.max_bias_percent) + " %");
        }
        if (gates.max_p95 && m.p95 > *gates.max_p95)
            failures.push_back(who + "p95 |rel err| " + Format(m.p95) + " (eps " +
                               Format(result.options.eps) + ") > --max-p95 " +
                               Format(*gates.max_p95));
        if (gates.max_z3_fraction) {
            if (!m.z)
                failures.push_back(who + "no standard errors for --max-z3-fraction");
            else if (m.z->values == 0)
                failures.push_back(who +
                                   "no value has a standard error (s_t = s_r = 0 everywhere): z "
                                   "undefined, --max-z3-fraction " +
                                   Format(*gates.max_z3_fraction));
            else if (m.z->fraction_above_3 > *gates.max_z3_fraction)
                failures.push_back(who + "fraction |z| > 3 " + Format(m.z->fraction_above_3) +
                                   " > --max-z3-fraction " + Format(*gates.max_z3_fraction));
        }
    }
    return failures;
}

std::vector<std::string> NoiseAgreementFailures(const ImageDiffResult& result) {
    std::vector<std::string> failures;
    const std::string region = result.options.mask ? " (rgb, in mask)" : " (rgb, all pixels)";
    for (const PairDiff& p : result.pairs) {
        const ErrorMetrics& m = GatedMetrics(p);
        const std::string who = p.pair.Label() + region + ": ";
        if (!m.z || m.z->values == 0) {
            failures.push_back(who +
                               "no value has a standard error: agreement within noise "
                               "cannot be tested");
        } else if (!m.z->passed) {
            failures.push_back(who + "per-value " + (m.z->welch_min_dof ? "Welch t" : "z") +
                               " test failed: " + Format(100.0 * m.z->accepted_fraction) +
                               " % of " + std::to_string(m.z->values) + " values accept (needs " +
                               Format(100.0 * result.options.min_accepted_fraction) +
                               " %; Sidak alpha " + Format(m.z->alpha) + ")");
        }
        const RegionBiasTest& t = p.region_bias;
        if (t.tested == 0) {
            failures.push_back(p.pair.Label() +
                               ": no region has a bias with a standard error: "
                               "the region bias cannot be tested");
            continue;
        }
        if (t.passed) continue;
        // The rejected regions, largest |bias| / se first, at most five named.
        std::vector<const RegionBias*> rejected;
        for (const RegionBias& r : t.regions)
            if (r.rejected) rejected.push_back(&r);
        std::sort(rejected.begin(), rejected.end(), [](const RegionBias* a, const RegionBias* b) {
            return std::abs(*a->bias) / a->std_error > std::abs(*b->bias) / b->std_error;
        });
        std::string line = p.pair.Label() + ": region bias rejected in " +
                           std::to_string(t.rejected) + " of " + std::to_string(t.tested) +
                           " regions (Sidak alpha " + Format(t.alpha) + "):";
        for (std::size_t i = 0; i < rejected.size() && i < 5; ++i)
            line += std::string(i ? "," : "") + " " + rejected[i]->region + " " +
                    Format(100.0 * *rejected[i]->bias, "%+.3g") + " % +- " +
                    Format(100.0 * rejected[i]->std_error, "%.2g") + " % (k " +
                    Format(rejected[i]->threshold, "%.3g") + ")";
        failures.push_back(line);
    }
    return failures;
}

std::string ImageDiffSummaryLine(const ImageDiffResult& result) {
    std::string line = "imgdiff " + std::to_string(result.width) + "x" +
                       std::to_string(result.height) + ", eps " + Format(result.options.eps);
    line += result.options.mask ? ", in mask '" + *result.options.mask + "' (" +
                                      std::to_string(result.mask_pixels) + " px)"
                                : ", all pixels";
    for (const PairDiff& p : result.pairs) {
        const ErrorMetrics& m = GatedMetrics(p);
        if (m.values == 0) {
            line += "; " + p.pair.Label() + ": no pixel, metrics undefined";
            continue;
        }
        line += "; " + p.pair.Label() + ": relmse " + Format(m.relmse) + ", bias " +
                (m.bias_percent ? Format(*m.bias_percent, "%+.3g") + " %" : "n/a") +
                ", p95 |rel err| " + Format(m.p95);
        if (m.z && m.z->values == 0)
            line += ", z undefined (no value has a standard error)";
        else if (m.z)
            line += ", |z|>3 " + Format(100.0 * m.z->fraction_above_3, "%.3g") + " %, sidak " +
                    (m.z->passed ? "pass" : "FAIL") + " (" +
                    Format(100.0 * m.z->accepted_fraction, "%.4g") + " % accept, alpha " +
                    Format(m.z->alpha) + ")";
        const std::vector<RegionBias>& regions = p.region_bias.regions;
        if (!regions.empty() && regions[0].tested)
            line += ", " + regions[0].region + " bias " +
                    Format(100.0 * *regions[0].bias, "%+.3g") + " % +- " +
                    Format(100.0 * regions[0].std_error, "%.2g") + " %, region test " +
                    (p.region_bias.passed ? "pass" : "FAIL");
        if (p.flip) {  // over the mask when there is one, like the metrics above
            const FlipStats& f = p.flip->in_mask ? *p.flip->in_mask : p.flip->all;
            if (f.values > 0) line += ", HDR-FLIP mean " + Format(f.mean);
        }
    }
    return line;
}

}  // namespace sssval
