// The chromatic walk (render/chromatic_walk.h) on its own, in a plane-parallel slab
// (docs/rendering.md#21-one-path-for-all-channels): each channel's reflectance and
// transmittance from the walk that picks a channel for every flight and scattering, against
// the plane-parallel kernel (mc/transport.h) walking that channel's medium alone (an
// independent estimator, the one `sssval mc` validates against MCML and the adding-doubling
// references); and the weight bound the docs prove, W_c q_c beta_c <= sum_k q_k beta_k, at
// every event of every walk. The channels differ by 8x in sigma_t and in g (0, 0.5, 0.9), so
// a wrong mixture density or a weight update for one kind of event only shows.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "core/errors.h"
#include "mc/layer_geometry.h"
#include "mc/transport.h"
#include "render/chromatic_walk.h"

using namespace sssval;
using namespace sssval::render;

namespace {

constexpr double kEta = 1.4;
constexpr double kThickness = 1.0;  // mm

mc::KernelMedium Channel(double mua, double mus, double g) {
    return mc::KernelMedium(Medium{mua, mus, g, kEta});
}

const std::array<mc::KernelMedium, 3> kMedia = {Channel(0.02, 1.0, 0.0), Channel(0.3, 3.0, 0.5),
                                                Channel(2.0, 6.0, 0.9)};

mc::LayerGeometry Slab(const mc::KernelMedium& m) {
    mc::LayerStack s;
    s.n_above = 1.0;
    s.n_below = 1.0;
    mc::Layer layer;
    layer.sigma_a = m.sigma_a;
    layer.sigma_s = m.sigma_s;
    layer.g = m.g;
    layer.n = kEta;
    layer.thickness = kThickness;
    s.layers = {layer};
    s.Validate();
    return mc::LayerGeometry(s);
}

// A collimated beam at 30 degrees onto the top face.
const mc::Entry kEntry{{0.0, 0.0, 0.0}, {0.5, 0.0, 0.8660254037844386}};

struct Tally {
    double sum = 0.0, sum2 = 0.0;
    void Add(double x) {
        sum += x;
        sum2 += x * x;
    }
    double Mean(double n) const { return sum / n; }
    double StdError(double n) const {
        const double m = sum / n;
        return std::sqrt(std::max(0.0, sum2 / n - m * m) / (n - 1.0));
    }
};

// The kernel's record: one channel's exit weight, up (R) or down (T).
struct KernelExit {
    double reflected = 0.0, transmitted = 0.0;
    void Specular(double) {}
    double& Absorbed(int) { return absorbed; }
    void RouletteGain(double) {}
    void Lost(double) {}
    void Exit(bool down, const Vec3&, double, double w, int, double) {
        (down ? transmitted : reflected) += w;
    }
    double absorbed = 0.0;
};

// The chromatic walk's record, checking the bound at every event.
struct ChromaticExit {
    scene::Rgb q, beta;
    double bound = 0.0;  // sum_k q_k beta_k
    double worst = 0.0;  // the largest W_c q_c beta_c / bound seen
    scene::Rgb reflected{}, transmitted{};
    void Check(const scene::Rgb& w) {
        for (std::size_t c = 0; c < 3; ++c) worst = std::max(worst, w[c] * q[c] * beta[c] / bound);
    }
    void Specular() {}
    void Lost() {}
    void Collision(const Vec3&, const Vec3&, const scene::Rgb& w, int) { Check(w); }
    void Exit(const Vec3&, const Vec3& direction, const Vec3&, const scene::Rgb& w, int) {
        Check(w);
        (direction.z > 0.0 ? transmitted : reflected) = w;
    }
};

}  // namespace

TEST_CASE("ChromaticMedium's preferences: albedo x (sigma_t,min / sigma_t,c)^k, checked k",
          "[render][mc][chromatic]") {
    const ChromaticMedium cycles(kMedia, 0.0), longer(kMedia, 2.0);
    for (std::size_t c = 0; c < 3; ++c) {
        CHECK(cycles.preference[c] == kMedia[c].albedo);
        const double ratio = kMedia[0].sigma_t / kMedia[c].sigma_t;
        CHECK(longer.preference[c] == Approx(kMedia[c].albedo * ratio * ratio).epsilon(1e-14));
    }
    // A channel of albedo 0 is never preferred; a clear channel (sigma_t = 0) is left out of
    // sigma_t,min (an absorbing one is not: 1 / 8 here).
    const ChromaticMedium black({Channel(1.0, 0.0, 0.0), Channel(0.0, 0.0, 0.0), kMedia[2]}, 1.0);
    CHECK(black.preference[0] == 0.0);
    CHECK(black.preference[1] == 0.0);
    CHECK(black.preference[2] == Approx(kMedia[2].albedo / 8.0).epsilon(1e-14));
    CHECK_THROWS_AS(ChromaticMedium(kMedia, -0.5), BadParameter);
    CHECK_THROWS_AS(ChromaticMedium(kMedia, kMaxLongFlights * 1.01), BadParameter);
    CHECK_THROWS_AS(ChromaticMedium(kMedia, std::nan("")), BadParameter);
}

TEST_CASE("The chromatic walk's R and T per channel equal the kernel's walk of that channel",
          "[render][mc][chromatic]") {
    // n walks each; z = difference / sqrt(se_a^2 + se_b^2) of independent estimates (different
    // seeds). 3 channels x R and T x 2 values of k = 12 comparisons at |z| <= 4.2: false
    // failures with probability 12 x 2.7e-5 = 3.2e-4. The bound is exact (to rounding). (At
    // k = 8 blue, whose sigma_t is 8x red's, is chosen with probability ~1e-7: its bound
    // is ~1e7 and its estimate heavy-tailed, off by 10 se in 60000 walks; hence the cap.)
    const double n = 200000.0;
    const auto walks = static_cast<std::uint64_t>(n);
    const mc::TransportControls controls{0.01, 0.1, 100000};  // threshold <= survival
    Tally kernel_r[3], kernel_t[3];
    for (std::size_t c = 0; c < 3; ++c) {
        const mc::LayerGeometry slab = Slab(kMedia[c]);
        for (std::uint64_t i = 0; i < walks; ++i) {
            mc::EventRng rng(7 + c, i);
            KernelExit exit;
            mc::TracePhoton<true, false>(slab, controls, kEntry, rng, exit);
            kernel_r[c].Add(exit.reflected);
            kernel_t[c].Add(exit.transmitted);
        }
    }
    const mc::LayerGeometry slab = Slab(kMedia[0]);  // the boundary only: one region
    const scene::Rgb throughput{1.0, 0.5, 0.2};
    for (const double k : {0.0, 2.0}) {
        const ChromaticMedium medium(kMedia, k);
        Tally r[3], t[3];
        double worst = 0.0;
        for (std::uint64_t i = 0; i < walks; ++i) {
            mc::EventRng rng(3, i);
            mc::PhotonRng choices(3, i, kChannelStreamBlock);
            ChromaticExit exit;
            const double total = throughput[0] + throughput[1] + throughput[2];
            for (std::size_t c = 0; c < 3; ++c) {
                exit.q[c] = throughput[c] / total;
                exit.beta[c] = medium.preference[c];
                exit.bound += exit.q[c] * exit.beta[c];
            }
            TraceChromatic(slab, medium, controls, kEntry, throughput, rng, choices, exit);
            worst = std::max(worst, exit.worst);
            for (std::size_t c = 0; c < 3; ++c) {
                r[c].Add(exit.reflected[c]);
                t[c].Add(exit.transmitted[c]);
            }
        }
        CHECK(worst <= 1.0 + 1e-12);
        CHECK(worst > 0.1);  // the bound is not vacuous
        for (std::size_t c = 0; c < 3; ++c) {
            for (int which = 0; which < 2; ++which) {
                const Tally& a = which ? t[c] : r[c];
                const Tally& b = which ? kernel_t[c] : kernel_r[c];
                const double se = std::hypot(a.StdError(n), b.StdError(n));
                INFO("k " << k << ", channel " << c << (which ? " T " : " R ") << a.Mean(n)
                          << " +- " << a.StdError(n) << ", kernel " << b.Mean(n) << " +- "
                          << b.StdError(n));
                CHECK(std::abs(a.Mean(n) - b.Mean(n)) <= 4.2 * se);
                // Power: at k = 0 a bias of 4.2 x 4 % x sqrt(2) ~ 24 % shows in every channel. At
                // k = 2 blue (8x red's sigma_t) is chosen rarely: its standard error is 5-20x
                // the kernel's, the price of the preference at such a ratio (the docs).
                CHECK(a.StdError(n) < (k == 0.0 ? 0.04 : 0.25) * b.Mean(n));
            }
        }
    }
}
