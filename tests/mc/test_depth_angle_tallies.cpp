// The MCML tallies (issue 11 section 2): absorption by depth A(z) and by radius and depth
// A(r, z), and Rd, Tt by exit angle alpha. Checked against exact references (Beer-Lambert
// absorption, the ballistic beam's exit angle), against the totals they must sum to, and for
// bitwise determinism over thread counts.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "mc/results.h"
#include "mc/simulation.h"
#include "tests/support/tolerances.h"

using namespace sssval::mc;

namespace {

SimulationConfig LayeredSlab() {
    SimulationConfig c;
    c.stack.n_above = 1.0;
    c.stack.n_below = 1.45;
    c.stack.layers = {Layer{0.3, 8.0, 0.8, 1.37, 0.4}, Layer{0.1, 3.0, 0.0, 1.45, 1.2}};
    c.tallies.radial = {2.0, 10};
    c.tallies.z_bins = 12;
    c.tallies.dz = 0.1;  // 1.2 mm of 1.6: the rest goes to the overflow bin
    c.tallies.alpha_bins = 6;
    c.seed = 5;
    return c;
}

double SumOf(const std::vector<Estimate>& v, double weight) {
    double s = 0.0;
    for (const Estimate& e : v) s += e.mean * weight;
    return s;
}

}  // namespace

TEST_CASE("A(z), A(r, z), Rd(alpha), Tt(alpha) sum to their totals in every mode",
          "[mc][tallies][mcml]") {
    for (Estimator estimator : {Estimator::kWeighted, Estimator::kAnalog}) {
        for (BoundaryMode boundary : {BoundaryMode::kSplit, BoundaryMode::kRandom}) {
            SimulationConfig c = LayeredSlab();
            c.estimator = estimator;
            c.boundary = boundary;
            const Results r = Summarize(Simulate(c, 0, 8000, 1), c);
            INFO(ToString(estimator) << ", " << ToString(boundary));
            // The same per-photon deposits summed in another grouping: equal to rounding.
            const double a_z = SumOf(r.a_z, c.tallies.dz) + r.a_z_overflow.mean;
            CHECK(a_z == Approx(r.absorbed.mean).epsilon(1e-12));
            CHECK(r.a_z_overflow.mean > 0);  // the grid stops above the bottom
            double a_rz = 0.0;
            const std::vector<double> edges = c.tallies.radial.Edges();
            for (int iz = 0; iz < c.tallies.z_bins; ++iz) {
                double row = r.a_rz_r_overflow[iz].mean;
                for (int ir = 0; ir < c.tallies.radial.bins; ++ir)
                    row += r.a_rz[ir][iz].mean * std::numbers::pi *
                           (edges[ir + 1] * edges[ir + 1] - edges[ir] * edges[ir]) * c.tallies.dz;
                CHECK(row == Approx(r.a_z[iz].mean * c.tallies.dz).epsilon(1e-10));
                a_rz += row;
            }
            CHECK(a_rz + r.a_z_overflow.mean == Approx(r.absorbed.mean).epsilon(1e-10));
            // Alpha: per sr over the exact cone-shell solid angles.
            double rd = 0.0, tt = 0.0;
            for (int ia = 0; ia < c.tallies.alpha_bins; ++ia) {
                const double omega =
                    2.0 * std::numbers::pi *
                    (std::cos(r.alpha_edges[ia]) - std::cos(r.alpha_edges[ia + 1]));
                rd += r.rd_alpha[ia].mean * omega;
                tt += r.tt_alpha[ia].mean * omega;
            }
            CHECK(rd == Approx(r.rd_total.mean).epsilon(1e-10));
            CHECK(tt == Approx(r.tt_total.mean).epsilon(1e-10));
            // Rd(r, alpha) over alpha is Rd(r) in each radial bin.
            for (int ir = 0; ir < c.tallies.radial.bins; ++ir) {
                double sum = 0.0;
                for (int ia = 0; ia < c.tallies.alpha_bins; ++ia) {
                    const double omega =
                        2.0 * std::numbers::pi *
                        (std::cos(r.alpha_edges[ia]) - std::cos(r.alpha_edges[ia + 1]));
                    sum += r.rd_r_alpha[ir][ia].mean * omega;
                }
                CHECK(sum == Approx(r.rd[ir].mean).epsilon(1e-10));
            }
        }
    }
}

TEST_CASE("A(z) of a purely absorbing half-space is Beer-Lambert", "[mc][tallies][mcml]") {
    // Index-matched, mus = 0: every photon is absorbed at depth z ~ mua exp(-mua z), so the
    // bin average of A(z) is (exp(-mua z_lo) - exp(-mua z_hi)) / dz exactly [Beer-Lambert].
    for (Estimator estimator : {Estimator::kWeighted, Estimator::kAnalog}) {
        SimulationConfig c;
        c.estimator = estimator;
        const double mua = 2.0;
        c.stack.layers = {Layer{mua, 0.0, 0.0, 1.0, sssval::kInfinity}};
        c.tallies.radial = {1.0, 4};
        c.tallies.z_bins = 10;
        c.tallies.dz = 0.1;
        c.seed = 9;
        const Results r = Summarize(Simulate(c, 0, 20000, 1), c);
        // 11 comparisons per estimator, 22 in all: Sidak bound for a family-wise false-failure
        // rate of 1e-3 (|z| <= 4.4).
        const double k = sssval::test::SidakSigmaBound(1e-3, 22);
        for (int iz = 0; iz < c.tallies.z_bins; ++iz) {
            const double lo = iz * c.tallies.dz, hi = (iz + 1) * c.tallies.dz;
            const double expected = (std::exp(-mua * lo) - std::exp(-mua * hi)) / c.tallies.dz;
            INFO(ToString(estimator) << " bin " << iz);
            CHECK(std::abs(sssval::test::ZScore(r.a_z[iz].mean, r.a_z[iz].std_error, expected)) <=
                  k);
        }
        const double tail = std::exp(-mua * 1.0);
        CHECK(std::abs(sssval::test::ZScore(r.a_z_overflow.mean, r.a_z_overflow.std_error, tail)) <=
              k);
        // Everything is absorbed on the axis: all of A(r, z) is in the first radial bin.
        CHECK(r.a_rz[1][0].mean == 0.0);
        CHECK(r.absorbed.mean == Approx(1.0).epsilon(1e-12));
    }
}

TEST_CASE("The ballistic beam leaves a clear slab at its incidence angle", "[mc][tallies][mcml]") {
    // A non-scattering slab between equal ambient indices: the transmitted light leaves at
    // the incidence angle (Snell's law twice), so all of Tt(alpha) is in that angle's bin,
    // and Rd(alpha) (the internal reflections) also leaves at it.
    SimulationConfig c;
    c.stack.n_above = 1.0;
    c.stack.n_below = 1.0;
    c.stack.layers = {Layer{0.5, 0.0, 0.0, 1.5, 1.0}};
    c.source.polar_angle = 0.5;  // 28.6 degrees: bin 3 of 10 (9 degrees each)
    c.tallies.radial = {5.0, 5};
    c.tallies.alpha_bins = 10;
    const Results r = Summarize(Simulate(c, 0, 2000, 1), c);
    const int bin = static_cast<int>(0.5 / (0.5 * std::numbers::pi / 10));
    REQUIRE(bin == 3);
    const double omega =
        2.0 * std::numbers::pi * (std::cos(r.alpha_edges[bin]) - std::cos(r.alpha_edges[bin + 1]));
    CHECK(r.tt_alpha[bin].mean * omega == Approx(r.tt_total.mean).epsilon(1e-12));
    CHECK(r.rd_alpha[bin].mean * omega == Approx(r.rd_total.mean).epsilon(1e-12));
    CHECK(r.tt_total.mean > 0.3);
    for (int ia = 0; ia < 10; ++ia)
        if (ia != bin) CHECK(r.tt_alpha[ia].mean == 0.0);
}

TEST_CASE("Energy conservation Rsp + Rd + A + Tt = 1 with the MCML tallies on",
          "[mc][tallies][mcml][energy]") {
    // Analog with random boundary choices: each photon ends in exactly one of them, so the
    // balance is 1 to rounding. Otherwise (weighted, or analog with Fresnel splitting, which
    // plays roulette after a split): 1 + the roulette gain, whose mean is 0; tested within
    // its standard error
    // (4 runs: Sidak bound for a family-wise false-failure rate of 1e-3).
    const double k = sssval::test::SidakSigmaBound(1e-3, 4);
    for (Estimator estimator : {Estimator::kWeighted, Estimator::kAnalog}) {
        for (BoundaryMode boundary : {BoundaryMode::kSplit, BoundaryMode::kRandom}) {
            SimulationConfig c = LayeredSlab();
            c.estimator = estimator;
            c.boundary = boundary;
            c.seed = 77;
            const Results r = Summarize(Simulate(c, 0, 8000, 1), c);
            const double balance =
                r.r_specular.mean + r.rd_total.mean + r.absorbed.mean + r.tt_total.mean;
            INFO(ToString(estimator) << ", " << ToString(boundary) << ": balance " << balance);
            if (estimator == Estimator::kAnalog && boundary == BoundaryMode::kRandom) {
                CHECK(balance == Approx(1.0).epsilon(1e-12));
            } else {
                CHECK(std::abs(balance - 1.0) <= k * r.roulette_gain.std_error + 1e-12);
            }
        }
    }
}

TEST_CASE("The MCML tallies are bitwise identical for any thread count", "[mc][tallies][mcml]") {
    const SimulationConfig c = LayeredSlab();
    const Tally one = Simulate(c, 0, 3 * kChunkPhotons + 17, 1);
    const Tally two = Simulate(c, 0, 3 * kChunkPhotons + 17, 2);
    CHECK(one == two);
    // A split range merged is the same tally too.
    Tally split = Simulate(c, 0, kChunkPhotons + 5, 2);
    split.Merge(Simulate(c, kChunkPhotons + 5, 2 * kChunkPhotons + 12, 2));
    CHECK(split == one);
    // And the checkpoint form of the tally reads back to the same bits.
    CHECK(Tally::FromJson(one.ToJson()) == one);
}

TEST_CASE("Off by default: the tally layout and its JSON are unchanged", "[mc][tallies][mcml]") {
    SimulationConfig c;
    c.stack.layers = {Layer{0.1, 1.0, 0.0, 1.3, sssval::kInfinity}};
    const Tally t = Simulate(c, 0, 100, 1);
    CHECK_FALSE(t.ToJson()["layout"].contains("z_bins"));
    CHECK_FALSE(t.ToJson()["layout"].contains("alpha_bins"));
    CHECK(t.layout().Cells() == kScalarCells + 1 + kArrayCells * c.tallies.radial.bins);
}

TEST_CASE("Bad MCML tally options name the field", "[mc][tallies][mcml]") {
    TallyOptions t;
    t.z_bins = 5;
    CHECK_THROWS_WITH(t.Validate(), Catch::Contains("tallies.dz"));
    t.dz = 0.1;
    CHECK_NOTHROW(t.Validate());
    t.alpha_bins = -1;
    CHECK_THROWS_WITH(t.Validate(), Catch::Contains("tallies.alpha_bins"));
}
