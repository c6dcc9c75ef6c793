// QD error against the exact extended-source profile (ext) versus the number of Gaussians
// (issue 13, item 3): "model only what a scene needs". Not a benchmark: prints a table.
//
// Skin1 R, G, B (Jensen 2001, eta = 1.3, g = 0, exact moments), semi-infinite. QD approximates
// ext (docs/formulas.md sections 4-5), so ext is the reference here, not the Monte Carlo. Two ways
// to spend N
// Gaussians:
//   ratio: the complete schedule over its full range (nu_min = 1e-4 / sigma_t'^2 up to
//          sigma_a tau = 50) with the geometric ratio s chosen (bisection) so it has N Gaussians;
//   range: s = golden ratio, the complete schedule's top end kept, nu_min raised until only N
//          Gaussians remain: the near field is given up first.
// Metrics over 0.1-20 transport mean free paths (the reports' range): r-weighted relative L1
// of 2 pi r R(r) against ext (500 log-spaced points, trapezoid in ln r), the worst relative
// error over 0.3-20 mfp, and the total over the range (QD / ext - 1).
//
// It first prints the thesis schedule's Gaussian count under the readings of its stopping test.
//
// Run: build-dir/bench/study_qd_count
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/materials.h"
#include "diffusion/extended_source.h"
#include "diffusion/quantized_diffusion.h"

using namespace sssval;

namespace {

struct Metrics {
    double l1 = 0.0, worst = 0.0, integral = 0.0;
};

Metrics Measure(const QuantizedDiffusion& qd, const std::vector<double>& radii,
                const std::vector<double>& exact, double mfp) {
    double diff = 0.0, ref = 0.0, model = 0.0;
    Metrics m;
    for (std::size_t i = 0; i < radii.size(); ++i) {
        const double r = radii[i], q = QdReflectance(qd, r).value;
        // trapezoid in ln r: weight r * (2 pi r) per unit ln r, ends halved
        const double w = (i == 0 || i + 1 == radii.size() ? 0.5 : 1.0) * r * r;
        diff += w * std::abs(q - exact[i]);
        ref += w * exact[i];
        model += w * q;
        if (r >= 0.3 * mfp) m.worst = std::max(m.worst, std::abs(q / exact[i] - 1.0));
    }
    m.l1 = diff / ref;
    m.integral = model / ref - 1.0;
    return m;
}

// The thesis schedule's stopping test under several readings of "w_R(i) w_i < 1e-6"
// (diffusion/README.md): Gaussians counted up to and including the first that passes.
void PrintThesisReadings(const char* name, const OpticalParams& p) {
    const GrosjeanCoeffs c = DeriveGrosjean(p, MomentMethod::Exact);
    const double s = 0.5 * (1.0 + std::sqrt(5.0)), eps = 1e-6;
    struct Bucket {
        double nu, w_r, w_i;
    };
    std::vector<Bucket> buckets;
    double nu = 2.0 * c.d_g / c.sigma_a;
    for (int k = 0; k < 400; ++k, nu /= s) {
        const double tau = nu / (c.d_g * (1.0 + s));
        const double w_i =
            std::exp(-c.sigma_a * tau) * -std::expm1(-c.sigma_a * (s - 1) * tau) / c.sigma_a;  // mm
        const double nu_i = c.d_g * (1.0 + s) * tau;
        const QdSourceWeights real = ComputeQdSourceWeights(nu_i, 0.0, kInfinity, 0.0, c);
        const QdSourceWeights image =
            ComputeQdSourceWeights(nu_i, 0.0, kInfinity, 2.0 * c.z_b_top, c);
        buckets.push_back(
            {nu_i, c.c_phi_top * (real.phi - image.phi) + c.c_e_top * (real.e + image.e), w_i});
    }
    double total = 0.0;
    for (const Bucket& b : buckets) total += c.alpha_prime * b.w_r * b.w_i;
    auto count = [&](auto below) {
        for (std::size_t i = 0; i < buckets.size(); ++i)
            if (below(buckets[i])) return static_cast<int>(i + 1);
        return -1;  // never
    };
    const double a = c.alpha_prime, pi = 3.141592653589793, st = c.sigma_t_prime;
    std::printf("%s thesis schedule, Gaussians until the test passes (-1: never):\n", name);
    std::printf("  w_R w_i (w_i in mm)                 %d\n",
                count([&](const Bucket& b) { return b.w_r * b.w_i < eps; }));
    std::printf("  alpha' w_R w_i                      %d\n",
                count([&](const Bucket& b) { return a * b.w_r * b.w_i < eps; }));
    std::printf("  alpha' w_R w_i / R_tot              %d\n",
                count([&](const Bucket& b) { return a * b.w_r * b.w_i / total < eps; }));
    std::printf("  w_R w_i / (4 pi D_G)                %d\n",
                count([&](const Bucket& b) { return b.w_r * b.w_i / (4 * pi * c.d_g) < eps; }));
    std::printf("  alpha' w_R w_i / (2 pi nu)          %d\n",
                count([&](const Bucket& b) { return a * b.w_r * b.w_i / (2 * pi * b.nu) < eps; }));
    std::printf("  w_R sigma_a w_i (dimensionless w_i) %d\n",
                count([&](const Bucket& b) { return b.w_r * c.sigma_a * b.w_i < eps; }));
    std::printf("  w_i alone (mm)                      %d\n",
                count([&](const Bucket& b) { return b.w_i < eps; }));
    std::printf("  w_i alone (mfp)                     %d\n",
                count([&](const Bucket& b) { return b.w_i * st < eps; }));
}

}  // namespace

int main() {
    const MeasuredMaterial& skin = FindMaterial("skin1");
    const char* channel[] = {"skin1 R", "skin1 G", "skin1 B"};
    for (int ch = 0; ch < 3; ++ch)
        PrintThesisReadings(channel[ch],
                            FromReduced(skin.sigma_a[ch], skin.sigma_s_prime[ch], 1.3));
    const MeasuredMaterial& marble = FindMaterial("marble");
    PrintThesisReadings("marble R", FromReduced(marble.sigma_a[0], marble.sigma_s_prime[0], 1.5));
    const int counts[] = {10, 15, 20, 25, 30, 36, 40, 45, 50, 60};
    const char* names[] = {"R", "G", "B"};
    for (int ch = 0; ch < 3; ++ch) {
        const OpticalParams p = FromReduced(skin.sigma_a[ch], skin.sigma_s_prime[ch], 1.3);
        const double mfp = p.MeanFreePath();
        const GrosjeanCoeffs c = DeriveGrosjean(p, MomentMethod::Exact);
        std::vector<double> radii, exact;
        for (int i = 0; i < 500; ++i) {
            radii.push_back(0.1 * mfp * std::pow(200.0, i / 499.0));
            exact.push_back(RdExtended(radii.back(), c).value);
        }
        ModelOptions base;
        const int default_count =
            static_cast<int>(PrepareQuantizedDiffusion(p, base).gaussians.size());
        std::printf(
            "skin1 %s (sigma_a %.3g, sigma_s' %.3g /mm, eta 1.3): default schedule %d "
            "Gaussians\n",
            names[ch], skin.sigma_a[ch], skin.sigma_s_prime[ch], default_count);
        std::printf(
            "  N | ratio s  L1      worst   integral | range nu_min/mfp^2  L1      worst"
            "   integral\n");
        for (int n : counts) {
            // ratio: bisection on s in (1, 8] for exactly n Gaussians (count falls as s grows)
            double lo = 1.0001, hi = 8.0;
            ModelOptions o = base;
            for (int it = 0; it < 200; ++it) {
                o.qd_ratio = 0.5 * (lo + hi);
                const int k = static_cast<int>(PrepareQuantizedDiffusion(p, o).gaussians.size());
                if (k > n)
                    lo = o.qd_ratio;
                else
                    hi = o.qd_ratio;
            }
            o.qd_ratio = hi;
            const QuantizedDiffusion by_ratio = PrepareQuantizedDiffusion(p, o);
            const Metrics a = Measure(by_ratio, radii, exact, mfp);
            // range: s = phi, raise nu_min (geometrically) until n Gaussians remain
            ModelOptions r = base;
            double nu_lo = 1e-4 * mfp * mfp, nu_hi = 1e4 * mfp * mfp;
            for (int it = 0; it < 200; ++it) {
                r.qd_nu_min = std::sqrt(nu_lo * nu_hi);
                const int k = static_cast<int>(PrepareQuantizedDiffusion(p, r).gaussians.size());
                if (k > n)
                    nu_lo = r.qd_nu_min;
                else
                    nu_hi = r.qd_nu_min;
            }
            r.qd_nu_min = nu_hi;
            const QuantizedDiffusion by_range = PrepareQuantizedDiffusion(p, r);
            const Metrics b = Measure(by_range, radii, exact, mfp);
            std::printf(" %2d | %2d %.3f %.5f %.5f %+.5f | %2d %.3g %.5f %.5f %+.5f\n", n,
                        static_cast<int>(by_ratio.gaussians.size()), o.qd_ratio, a.l1, a.worst,
                        a.integral, static_cast<int>(by_range.gaussians.size()),
                        r.qd_nu_min / (mfp * mfp), b.l1, b.worst, b.integral);
        }
    }
    return 0;
}
