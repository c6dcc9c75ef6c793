// Metrics of compare/metrics.h on synthetic profiles with closed-form annulus integrals, and
// the pairing rules of compare/pairing.h.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "compare/comparison.h"
#include "compare/metrics.h"
#include "compare/pairing.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kPi = std::numbers::pi;

// 2-D Gaussian G(r) = exp(-r^2 / 2 nu) / (2 pi nu) (the building block of quantized
// diffusion); int_lo^hi 2 pi r G dr = exp(-lo^2 / 2 nu) - exp(-hi^2 / 2 nu).
struct Gaussian {
    double nu;
    double operator()(double r) const { return std::exp(-r * r / (2 * nu)) / (2 * kPi * nu); }
    double Annulus(double lo, double hi) const {
        return std::exp(-lo * lo / (2 * nu)) - std::exp(-hi * hi / (2 * nu));
    }
};

// Classical-dipole-shaped profile R(r) = sum_z z (1 + s d) e^{-s d} / d^3 / (4 pi), d = sqrt(r^2
// + z^2). Since d/dr [e^{-s d} / d] = -r (1 + s d) e^{-s d} / d^3, its annulus integral is
// (1/2) sum_z z [e^{-s d(lo)} / d(lo) - e^{-s d(hi)} / d(hi)] (docs/formulas.md#2-classical-dipole,
// derivation note).
struct DipoleShape {
    double sigma_tr, z_r, z_v;
    static double Term(double z, double s, double r) {
        const double d = std::hypot(r, z);
        return z * (1 + s * d) * std::exp(-s * d) / (d * d * d);
    }
    double operator()(double r) const {
        return (Term(z_r, sigma_tr, r) + Term(z_v, sigma_tr, r)) / (4 * kPi);
    }
    double Annulus(double lo, double hi) const {
        double sum = 0;
        for (double z : {z_r, z_v}) {
            const double d_lo = std::hypot(lo, z), d_hi = std::hypot(hi, z);
            sum += z * (std::exp(-sigma_tr * d_lo) / d_lo - std::exp(-sigma_tr * d_hi) / d_hi);
        }
        return 0.5 * sum;
    }
};

double AreaOf(double lo, double hi) {
    return kPi * (hi * hi - lo * lo);
}

template <typename F>
RadialFunction Wrap(F f) {
    return [f](double r) { return Evaluation{f(r), kValid}; };
}

// Bins [edges[i], edges[i+1]) whose MC mean is the exact annulus average of `truth`, with a
// relative standard error `rel_se`.
template <typename F>
std::vector<McBin> ExactBins(const F& truth, const std::vector<double>& edges, double rel_se) {
    std::vector<McBin> bins;
    for (size_t i = 0; i + 1 < edges.size(); ++i) {
        const double lo = edges[i], hi = edges[i + 1];
        const double mean = truth.Annulus(lo, hi) / AreaOf(lo, hi);
        bins.push_back({lo, hi, mean, rel_se * mean});
    }
    return bins;
}

std::vector<double> LinearEdges(double step, int count) {
    std::vector<double> edges;
    for (int i = 0; i <= count; ++i) edges.push_back(step * i);
    return edges;
}

}  // namespace

TEST_CASE("Annulus averages match closed-form annulus integrals, including the bin at r = 0",
          "[metrics]") {
    // skin1-R classical dipole parameters (docs/formulas.md#104-dipole-profiles): the shape varies
    // fastest at r -> 0.
    const DipoleShape dipole{0.272235, 1.295337, 5.790325};
    const Gaussian gaussian{1e-3};  // nu = 1e-3 mm^2: a QD near-field Gaussian, width 0.03 mm
    for (auto [lo, hi] : {std::pair{0.0, 0.01}, {0.0, 1.0}, {0.3, 0.4}, {5.0, 7.5}, {19.0, 20.0}}) {
        CAPTURE(lo, hi);
        const Evaluation d = AnnulusAverage(Wrap(dipole), lo, hi);
        // Quadrature tolerance 1e-8 relative; the closed form is exact to rounding.
        CHECK_THAT(d.value, WithinRel(dipole.Annulus(lo, hi) / AreaOf(lo, hi), 1e-8));
        CHECK(d.flags == kValid);
    }
    for (auto [lo, hi] : {std::pair{0.0, 0.01}, {0.0, 0.2}, {0.02, 0.05}, {0.1, 0.15}}) {
        CAPTURE(lo, hi);
        CHECK_THAT(AnnulusAverage(Wrap(gaussian), lo, hi).value,
                   WithinRel(gaussian.Annulus(lo, hi) / AreaOf(lo, hi), 1e-8));
    }
    // An empty or reversed annulus is flagged, never divided by zero.
    CHECK(AnnulusAverage(Wrap(dipole), 1.0, 1.0).flags & kOutsideDomain);
    CHECK(AnnulusAverage(Wrap(dipole), 2.0, 1.0).value == 0.0);
}

TEST_CASE("Bin averaging is exact where point sampling at the bin midpoint is badly wrong",
          "[metrics]") {
    // A narrow Gaussian (sqrt(nu) = 0.025 mm) in linear bins of twice that width: the MC bins
    // hold the exact annulus averages, as an infinitely long MC run would.
    const Gaussian gaussian{6.25e-4};
    const std::vector<McBin> mc = ExactBins(gaussian, LinearEdges(0.05, 10), 1e-3);
    const std::vector<BinComparison> bins = CompareBins(Wrap(gaussian), mc);
    REQUIRE(bins.size() == 10);
    for (const BinComparison& b : bins) {
        REQUIRE(b.rel_error);
        // The averaged model is the MC up to the quadrature tolerance (1e-8).
        CHECK_THAT(*b.rel_error, WithinAbs(0.0, 1e-7));
    }
    // Point sampling the first bin at r = 0.025 mm: closed-form error G(h/2) A / I - 1.
    const double h = 0.05;
    const double point_error = gaussian(h / 2) * AreaOf(0, h) / gaussian.Annulus(0, h) - 1;
    CHECK_THAT(bins[0].model_at_mid / bins[0].mc.mean - 1, WithinRel(point_error, 1e-12));
    CHECK(point_error > 0.35);  // 2 e^{-1/2} / (1 - e^{-2}) - 1 = +40 %: larger than any model
                                // error the report must resolve
    // The bin-averaged comparison of an exact model scores zero; point sampling does not.
    const ProfileMetrics m = ComputeProfileMetrics(bins, {0.0, 20.0}, 1.0, 0.1);
    CHECK_THAT(*m.all.l1, WithinAbs(0.0, 1e-7));
    CHECK_THAT(*m.all.max_abs_rel_error, WithinAbs(0.0, 1e-7));
}

TEST_CASE("Relative L1, L2, integral and max errors on a hand-computed two-bin case", "[metrics]") {
    // Bins [0,1) and [1,2) mm: areas pi and 3 pi, widths 1; A_i * mc_i = 1 for both.
    const std::vector<McBin> mc = {{0.0, 1.0, 1 / kPi, 0.1 / kPi},
                                   {1.0, 2.0, 1 / (3 * kPi), 0.5 / (3 * kPi)}};
    // Model: +50 % in bin 1, -80 % in bin 2 (piecewise constant, so averages are exact).
    const RadialFunction model = [](double r) {
        return Evaluation{r < 1 ? 1.5 / kPi : 0.2 / (3 * kPi), kValid};
    };
    const std::vector<BinComparison> bins = CompareBins(model, mc);
    CHECK_THAT(*bins[0].rel_error, WithinAbs(0.5, 1e-12));
    CHECK_THAT(*bins[1].rel_error, WithinAbs(-0.8, 1e-12));
    CHECK_THAT(*bins[0].z_score, WithinAbs(5.0, 1e-12));
    CHECK_THAT(*bins[1].z_score, WithinAbs(-1.6, 1e-12));

    // Bin 2 has a 50 % MC error: above the 20 % limit, so not "resolved".
    const RangeMetrics m = ComputeRangeMetrics(bins, {0.0, 10.0}, 0.2);
    CHECK(m.bins == 2);
    CHECK(m.resolved_bins == 1);
    CHECK_THAT(m.model_integral, WithinRel(1.7, 1e-12));
    CHECK_THAT(m.mc_integral, WithinRel(2.0, 1e-12));
    CHECK_THAT(m.mc_integral_stderr, WithinRel(std::hypot(0.1, 0.5), 1e-12));
    CHECK_THAT(*m.integral_rel_error, WithinAbs(-0.15, 1e-12));
    CHECK_THAT(*m.l1, WithinRel((0.5 + 0.8) / 2, 1e-12));
    CHECK_THAT(*m.l2, WithinRel(std::sqrt((0.25 + 0.64) / 2), 1e-12));
    CHECK_THAT(*m.mc_noise_l1, WithinRel(std::sqrt(2 / kPi) * (0.1 + 0.5) / 2, 1e-12));
    CHECK_THAT(*m.max_abs_rel_error, WithinAbs(0.5, 1e-12));  // bin 2's 0.8 is unresolved
    CHECK(m.r_at_max == 0.5);
    CHECK_THAT(*m.max_abs_z, WithinAbs(5.0, 1e-12));
    CHECK(*m.fraction_within_2sigma == 0.5);
    // With a looser resolution limit bin 2 counts.
    CHECK_THAT(*ComputeRangeMetrics(bins, {0.0, 10.0}, 0.6).max_abs_rel_error,
               WithinAbs(0.8, 1e-12));
}

TEST_CASE("A uniformly scaled model has that relative error in every metric and band",
          "[metrics]") {
    const DipoleShape dipole{0.272235, 1.295337, 5.790325};
    const double mfp = 1.295337;  // skin1-R, 1 / sigma_t'
    const std::vector<McBin> mc = ExactBins(dipole, LinearEdges(0.1 * mfp, 250), 0.01);
    const double scale = 1.07;
    const RadialFunction model = [&](double r) { return Evaluation{scale * dipole(r), kValid}; };
    const ProfileMetrics m = ComputeProfileMetrics(CompareBins(model, mc), {0.1, 20.0}, mfp, 0.05);
    for (const RangeMetrics* band : {&m.all, &m.near, &m.mid, &m.far}) {
        CAPTURE(band->range.min, band->range.max);
        // 1e-7: the quadrature tolerance (1e-8) on both sides, summed over bins.
        CHECK_THAT(*band->integral_rel_error, WithinAbs(0.07, 1e-7));
        CHECK_THAT(*band->l1, WithinAbs(0.07, 1e-7));
        CHECK_THAT(*band->l2, WithinAbs(0.07, 1e-7));
        CHECK_THAT(*band->max_abs_rel_error, WithinAbs(0.07, 1e-7));
    }
    // Linear bins of 0.1 mfp: midpoints 0.05, 0.15, ... mfp; [0.1, 20) holds midpoints
    // 0.15 ... 19.95, i.e. bins 1 ... 199; near < 1 mfp is bins 1-9, mid 10-49, far 50-199.
    CHECK(m.all.bins == 199);
    CHECK(m.near.bins == 9);
    CHECK(m.mid.bins == 40);
    CHECK(m.far.bins == 150);
    CHECK_THAT(m.all.covered_lo, WithinRel(0.1 * mfp, 1e-12));
    CHECK_THAT(m.all.covered_hi, WithinRel(20.0 * mfp, 1e-12));
    CHECK_THAT(m.mid.covered_lo, WithinRel(1.0 * mfp, 1e-12));
    CHECK_THAT(m.far.covered_lo, WithinRel(5.0 * mfp, 1e-12));
}

TEST_CASE("Band errors add up: different errors near and far", "[metrics]") {
    const DipoleShape dipole{0.272235, 1.295337, 5.790325};
    const double mfp = 1.295337;
    const std::vector<McBin> mc = ExactBins(dipole, LinearEdges(0.1 * mfp, 200), 0.0);
    // +10 % inside 1 mfp, -20 % beyond (bin edges fall on 1 mfp, so no bin straddles it).
    const RadialFunction model = [&](double r) {
        return Evaluation{(r < mfp ? 1.1 : 0.8) * dipole(r), kValid};
    };
    const ProfileMetrics m = ComputeProfileMetrics(CompareBins(model, mc), {0.0, 20.0}, mfp, 0.1);
    const double near = dipole.Annulus(0, mfp), rest = dipole.Annulus(mfp, 20 * mfp);
    CHECK_THAT(*m.all.l1, WithinRel((0.1 * near + 0.2 * rest) / (near + rest), 1e-7));
    CHECK_THAT(*m.all.integral_rel_error,
               WithinRel((0.1 * near - 0.2 * rest) / (near + rest), 1e-6));
    CHECK_THAT(*m.near.l1, WithinRel(0.1, 1e-7));
    CHECK_THAT(*m.far.l1, WithinRel(0.2, 1e-7));
    // A zero MC error gives no z-scores and no noise floor, but no NaN anywhere.
    CHECK_FALSE(m.all.max_abs_z);
    CHECK_FALSE(m.all.fraction_within_2sigma);
    CHECK(*m.all.mc_noise_l1 == 0.0);
    // Zero standard error: every bin is resolved (0 <= limit * mean).
    CHECK(m.all.resolved_bins == m.all.bins);
}

TEST_CASE("Empty MC bins leave the relative error undefined instead of infinite", "[metrics]") {
    const std::vector<McBin> mc = {{0.0, 1.0, 0.0, 0.0}, {1.0, 2.0, 0.0, 1e-3}};
    const RadialFunction model = [](double) { return Evaluation{1e-2, kNotConverged}; };
    const std::vector<BinComparison> bins = CompareBins(model, mc);
    CHECK_FALSE(bins[0].rel_error);
    CHECK_FALSE(bins[0].z_score);
    CHECK_THAT(*bins[1].z_score, WithinRel(10.0, 1e-12));
    const RangeMetrics m = ComputeRangeMetrics(bins, {0.0, 10.0}, 0.1);
    CHECK_FALSE(m.integral_rel_error);
    CHECK_FALSE(m.l1);
    CHECK_FALSE(m.max_abs_rel_error);
    CHECK(m.resolved_bins == 0);
    CHECK(m.flags & kNotConverged);  // model flags travel into the metrics
    // Nothing in range: empty metrics.
    CHECK(ComputeRangeMetrics(bins, {5.0, 10.0}, 0.1).bins == 0);
}

TEST_CASE("Totals: relative error and z-score", "[metrics]") {
    const TotalComparison t = CompareTotal({0.45, kValid}, 0.5, 0.01);
    CHECK_THAT(*t.rel_error, WithinAbs(-0.1, 1e-12));
    CHECK_THAT(*t.z_score, WithinAbs(-5.0, 1e-12));
    CHECK_FALSE(CompareTotal({0.1, kValid}, 0.0, 0.0).rel_error);
}

TEST_CASE(
    "Pairings: multiple-scattering models vs MC multiple, +ss vs total, dipole as the "
    "thesis used it",
    "[metrics]") {
    const std::vector<const ModelInfo*> models = {FindModel("dipole"), FindModel("bd"),
                                                  FindModel("burley"), FindModel("ss")};
    const std::vector<Pairing> rows = MakePairings(models);
    REQUIRE(rows.size() == 8);
    const std::vector<std::pair<std::string, McTally>> expected = {
        {"dipole", McTally::kMultiple},    {"dipole+ss", McTally::kTotal},
        {"dipole@total", McTally::kTotal}, {"bd", McTally::kMultiple},
        {"bd+ss", McTally::kTotal},        {"bd@total", McTally::kTotal},
        {"burley", McTally::kTotal},       {"ss", McTally::kSingle}};
    for (size_t i = 0; i < rows.size(); ++i) {
        CHECK(rows[i].id == expected[i].first);
        CHECK(rows[i].tally == expected[i].second);
        CHECK_FALSE(rows[i].description.empty());
    }
    CHECK(ModelNames(rows[4].models) == std::vector<std::string>{"bd", "ss-exact"});
    CHECK(rows[2].description.find("thesis") != std::string::npos);
}

TEST_CASE("Each row is compared against the tally its pairing names", "[metrics]") {
    // Constant synthetic tallies: total 1, multiple 2, single 3 (mm^-2) in one bin [0, 1) mm;
    // the in-range MC integral of a row then tells which tally it used.
    McTallies mc;
    mc.rd = {{0.0, 1.0, 1.0, 0.01}};
    mc.rd_multiple = {{0.0, 1.0, 2.0, 0.01}};
    mc.rd_single = {{0.0, 1.0, 3.0, 0.01}};
    mc.rd_total = {1.0, 0.01};
    mc.rd_multiple_total = {2.0, 0.01};
    mc.rd_single_total = {3.0, 0.01};
    CompareOptions options;
    options.models = {FindModel("dipole"), FindModel("ss")};
    options.range_mfp = {0.0, 100.0};
    const OpticalParams skin1_red = FromReduced(0.032, 0.74, 1.3);
    const MediumComparison c = CompareMedium("skin1:R", skin1_red, mc, options);
    REQUIRE(c.rows.size() == 4);
    const std::vector<double> expected_mc = {2.0, 1.0, 1.0, 3.0};  // dipole, +ss, @total, ss
    for (size_t i = 0; i < c.rows.size(); ++i) {
        CAPTURE(c.rows[i].pairing.id, c.rows[i].error);
        REQUIRE(c.rows[i].error.empty());
        CHECK_THAT(c.rows[i].reflectance.metrics.all.mc_integral,
                   WithinRel(expected_mc[i] * kPi, 1e-12));
        CHECK(c.rows[i].reflectance.total.mc == expected_mc[i]);
        CHECK_FALSE(c.rows[i].has_transmittance);  // semi-infinite medium
    }
}

TEST_CASE("A semi-infinite-only model is flagged for a slab; a slab model is not", "[metrics]") {
    McTallies mc;
    mc.rd = mc.rd_multiple = mc.rd_single = mc.tt = mc.tt_multiple = {{0.0, 1.0, 1.0, 0.01}};
    mc.rd_total = mc.rd_multiple_total = mc.tt_total = mc.tt_multiple_total = {1.0, 0.01};
    CompareOptions options;
    options.models = {FindModel("dipole"), FindModel("qd")};
    options.range_mfp = {0.0, 100.0};
    OpticalParams slab = FromReduced(0.05, 2.0, 1.3);
    slab.thickness = 1.0;
    const MediumComparison c = CompareMedium("slab", slab, mc, options);
    REQUIRE(c.rows.size() == 6);  // dipole, dipole+ss, dipole@total, qd, qd+ss, qd@total
    CHECK(c.rows[0].reflectance.metrics.all.flags & kSemiInfiniteOnly);
    CHECK_FALSE(c.rows[3].reflectance.metrics.all.flags & kSemiInfiniteOnly);
    // T(r) only for rows of one model that defines it: qd and qd@total, not qd+ss.
    CHECK(c.rows[3].has_transmittance);
    CHECK_FALSE(c.rows[4].has_transmittance);
    CHECK(c.rows[5].has_transmittance);
    CHECK_FALSE(c.rows[0].has_transmittance);  // the dipole has no T(r)
}

TEST_CASE("Models are compared per incident photon: scaled by the entry transmittance",
          "[metrics]") {
    // The MC counts per incident photon, the models per photon that entered: halving the
    // entry transmittance halves every model value and total the comparison reports.
    McTallies mc;
    mc.rd = mc.rd_multiple = mc.rd_single = {{0.5, 1.0, 0.01, 0.001}};
    mc.rd_total = mc.rd_multiple_total = mc.rd_single_total = {0.5, 0.01};
    CompareOptions options;
    options.models = {FindModel("bd")};
    options.range_mfp = {0.0, 100.0};
    const OpticalParams skin1_red = FromReduced(0.032, 0.74, 1.3);
    const MediumComparison whole = CompareMedium("skin1:R", skin1_red, mc, options);
    mc.entry_transmittance = 0.5;
    const MediumComparison half = CompareMedium("skin1:R", skin1_red, mc, options);
    REQUIRE(whole.rows.size() == half.rows.size());
    for (size_t i = 0; i < whole.rows.size(); ++i) {
        CAPTURE(whole.rows[i].pairing.id);
        CHECK_THAT(half.rows[i].reflectance.total.model,
                   WithinRel(0.5 * whole.rows[i].reflectance.total.model, 1e-15));
        CHECK_THAT(half.rows[i].reflectance.bins.front().model,
                   WithinRel(0.5 * whole.rows[i].reflectance.bins.front().model, 1e-15));
    }
}
