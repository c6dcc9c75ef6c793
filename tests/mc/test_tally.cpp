// Tallies (mc/tally.h, mc/results.h): exact fixed-point sums, exact variances, lossless JSON,
// bin edges, and the normalization of binned results.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "mc/photon_record.h"
#include "mc/results.h"
#include "mc/simulation.h"

using namespace sssval::mc;
using Catch::Matchers::Contains;

namespace {

// A tally of `values`, one photon each, in scalar cell kRdTotal.
Tally TallyOf(const std::vector<double>& values) {
    Tally t(TallyLayout{.layers = 1, .radial_bins = 4});
    const int cell = kRdTotal;
    for (double v : values) {
        std::vector<double> x(static_cast<std::size_t>(t.layout().Cells()), 0.0);
        x[cell] = v;
        t.AddPhoton(x.data(), &cell, 1, 1);
    }
    return t;
}

}  // namespace

TEST_CASE("CellSums add exactly, with signs, in any order", "[mc][tally]") {
    CellSums a, b;
    // Includes large totals (repeated roulette boosts) that take the 128-bit path.
    const std::vector<double> values = {0.1,   1e-9, -0.3, 0.7,  3.5, -7.9,
                                        1e-18, 0.25, 12.5, -1e6, 3e11};
    for (double v : values) a.Add(v);
    for (auto it = values.rbegin(); it != values.rend(); ++it) b.Add(*it);
    CHECK(a == b);
    // Each value is rounded once to 2^-60 (8.7e-19): the sum is within that per value.
    double reference = 0.0;
    for (double v : values) reference += v;
    CHECK(a.Sum() == Approx(reference).margin(1e-17));
    // The wide path (|x| * 2^60 >= 2^63) is exact as well: large totals cancel to zero.
    CellSums big;
    big.Add(12.5);
    big.Add(3e11);
    CHECK(big.Sum() == 3e11 + 12.5);
    big.Add(-3e11);
    big.Add(-12.5);
    CHECK(big.Sum() == 0.0);
    CHECK(big.s2[0] + big.s2[1] + big.s2[2] != 0);  // the squares stay
    CHECK(big.s1[0] == 0);
    CHECK(big.s1[1] == 0);
    CHECK(big.s1[2] == 0);
    // 1 + 2^-60 - 1 cancels exactly in integers (it would not in double).
    CellSums c;
    c.Add(1.0);
    c.Add(0x1p-60);
    c.Add(-1.0);
    CHECK(c.Sum() == 0x1p-60);
}

TEST_CASE("Standard errors are the per-photon sample formula and exactly 0 when constant",
          "[mc][tally]") {
    const Tally constant = TallyOf(std::vector<double>(1000, 0.37));
    CHECK(CellEstimate(constant, kRdTotal).mean == Approx(0.37).epsilon(1e-15));
    CHECK(CellEstimate(constant, kRdTotal).std_error == 0.0);
    CHECK(CellEstimate(TallyOf(std::vector<double>(77, 12.25)), kRdTotal).std_error == 0.0);
    // Beyond 2^40 per photon (physically impossible) is refused, as is NaN.
    CHECK_THROWS_AS(TallyOf({0x1p41}), std::logic_error);
    CHECK_THROWS_AS(TallyOf({std::nan("")}), std::logic_error);

    const std::vector<double> v = {0.0, 0.5, 1.0, 0.25, 0.75, 0.125, 9.5};
    double mean = 0, ss = 0;
    for (double x : v) mean += x / v.size();
    for (double x : v) ss += (x - mean) * (x - mean);
    const double se = std::sqrt(ss / (v.size() - 1) / v.size());
    const Estimate e = CellEstimate(TallyOf(v), kRdTotal);
    CHECK(e.mean == Approx(mean).epsilon(1e-15));
    CHECK(e.std_error == Approx(se).epsilon(1e-14));
}

TEST_CASE("Tally JSON is lossless and rejects malformed data with the key named", "[mc][tally]") {
    SimulationConfig c;
    c.stack.layers = {Layer{0.2, 3.0, 0.3, 1.3, 0.5}};
    c.tallies.radial = {2.0, 8, true, 0.01};
    c.tallies.path_bins = 3;
    c.tallies.path_max = 5.0;
    const Tally t = Simulate(c, 0, 3000, 1);
    const nlohmann::json json = t.ToJson();
    CHECK(Tally::FromJson(nlohmann::json::parse(json.dump())) == t);

    nlohmann::json bad = json;
    bad["sum"][3] = "xyz";
    CHECK_THROWS_WITH(Tally::FromJson(bad), Contains("tally.sum[3]"));
    bad = json;
    bad["sum_sq"].erase(0);
    CHECK_THROWS_WITH(Tally::FromJson(bad), Contains("tally.sum_sq"));
    bad = json;
    bad.erase("photons");
    CHECK_THROWS_WITH(Tally::FromJson(bad), Contains("photons"));
    bad = json;
    bad["layout"]["radial_bins"] = -1;
    CHECK_THROWS_WITH(Tally::FromJson(bad), Contains("radial_bins"));
    bad = json;
    bad["format"] = "other";
    CHECK_THROWS_WITH(Tally::FromJson(bad), Contains("tally.format"));
    CHECK_THROWS_AS(Tally::FromJson(nlohmann::json::array()), std::invalid_argument);

    Tally other(TallyLayout{.layers = 2, .radial_bins = 8, .path_bins = 3});
    Tally copy = t;
    CHECK_THROWS_AS(copy.Merge(other), std::invalid_argument);
}

TEST_CASE("Radial bins: edges, log spacing and the binner agree", "[mc][tally]") {
    const RadialBins linear{2.0, 2000};
    const std::vector<double> e = linear.Edges();
    CHECK(e.front() == 0.0);
    CHECK(e.back() == 2.0);
    CHECK(e[1] == Approx(0.001).epsilon(1e-15));
    const RadialBins log{10.0, 5, true, 0.01};
    const std::vector<double> l = log.Edges();
    REQUIRE(l.size() == 6);
    CHECK(l[1] == 0.01);
    CHECK(l[2] == Approx(0.01 * std::pow(1000.0, 0.25)).epsilon(1e-14));
    CHECK(l[5] == 10.0);
    for (const RadialBins& bins : {linear, log}) {
        const RadialBinner binner(bins);
        const std::vector<double> edges = bins.Edges();
        for (int b = 0; b < bins.bins; ++b) {
            CHECK(binner.Bin(edges[b]) == b);  // an edge belongs to the bin above it
            CHECK(binner.Bin(0.5 * (edges[b] + edges[b + 1])) == b);
            CHECK(binner.Bin(std::nextafter(edges[b + 1], 0.0)) == b);
        }
        CHECK(binner.Bin(bins.r_max) == -1);  // overflow, never the last bin
        CHECK(binner.Bin(1e9) == -1);
    }
}

TEST_CASE("Summarize divides binned weight by the annulus area", "[mc][tally]") {
    SimulationConfig c;
    c.stack.layers = {Layer{0.1, 1.0, 0.0, 1.0, sssval::kInfinity}};
    c.tallies.radial = {2.0, 2};
    const TallyLayout layout = LayoutFor(c.tallies, 1);
    Tally t(layout);
    PhotonRecord record(layout, c.tallies);
    // Two photons: weight 0.5 exits at r = 1.5 (bin 1), 1.0 exits at r = 3 (overflow).
    record.Exit(false, {1.5, 0.0, 0.0}, 1.0, 0.5, 3, 2.0);
    record.Finish(t, 3);
    record.Exit(false, {0.0, 3.0, 0.0}, 1.0, 1.0, 1, 2.0);
    record.Finish(t, 1);
    const Results r = Summarize(t, c);
    CHECK(r.rd[1].mean == Approx(0.25 / (std::numbers::pi * (4.0 - 1.0))).epsilon(1e-15));
    CHECK(r.rd_multiple_r[1].mean == r.rd[1].mean);
    CHECK(r.rd_single_r[1].mean == 0.0);
    CHECK(r.rd[0].mean == 0.0);
    CHECK(r.rd_overflow.mean == 0.5);
    CHECK(r.rd_single.mean == 0.5);
    CHECK(r.rd_total.mean == 0.75);
    CHECK(r.events == 4);
    SimulationConfig other = c;
    other.tallies.radial.bins = 3;
    CHECK_THROWS_AS(Summarize(t, other), std::invalid_argument);
}

TEST_CASE("MeasureRadiusFrom bins exits by Euclidean distance from the centre", "[mc][tally]") {
    SimulationConfig c;
    c.stack.layers = {Layer{0.1, 1.0, 0.0, 1.0, sssval::kInfinity}};
    c.tallies.radial = {4.0, 4};
    const TallyLayout layout = LayoutFor(c.tallies, 1);
    Tally lateral(layout), euclidean(layout);
    PhotonRecord flat(layout, c.tallies), curved(layout, c.tallies);
    curved.MeasureRadiusFrom({0.0, 0.0, 1.0});
    // Exit at (0, 1.5, 3): lateral distance 1.5 (bin 1); from (0, 0, 1) it is 2.5 (bin 2).
    flat.Exit(false, {0.0, 1.5, 3.0}, 1.0, 1.0, 2, 1.0);
    flat.Finish(lateral, 2);
    curved.Exit(false, {0.0, 1.5, 3.0}, 1.0, 1.0, 2, 1.0);
    curved.Finish(euclidean, 2);
    CHECK(lateral.Cell(layout.ArrayIndex(kRdR, 1)).Sum() == 1.0);
    CHECK(euclidean.Cell(layout.ArrayIndex(kRdR, 2)).Sum() == 1.0);
    CHECK(euclidean.Cell(layout.ArrayIndex(kRdR, 1)).Sum() == 0.0);
}

TEST_CASE("PhotonRecord lists every cell once when a photon touches all of them, again and again",
          "[mc][tally]") {
    // The smallest layout (one layer, one radial bin: 21 cells, fewer than the touched list's
    // first 256 slots) with each photon hitting every cell, most of them twice: the list's
    // spare slot and the counting without a branch (photon_record.h, Add) must still give each
    // cell its per-photon total once. The reference adds the totals worked out by hand here
    // through CellSums::Add, one photon at a time.
    SimulationConfig c;
    c.stack.layers = {Layer{0.1, 1.0, 0.0, 1.0, sssval::kInfinity}};
    c.tallies.radial = {1.0, 1};
    const TallyLayout layout = LayoutFor(c.tallies, 1);
    REQUIRE(layout.Cells() == 21);
    Tally t(layout);
    PhotonRecord record(layout, c.tallies);
    std::vector<CellSums> reference(static_cast<std::size_t>(layout.Cells()));
    for (int photon = 0; photon < 3; ++photon) {
        const double w = 0.125 * (photon + 1);  // exact binary fractions: sums exact in double
        std::vector<double> total(static_cast<std::size_t>(layout.Cells()), 0.0);
        auto expect = [&](int cell, double x) { total[static_cast<std::size_t>(cell)] += x; };
        for (int round = 0; round < 2; ++round) {
            for (bool transmitted : {false, true}) {
                const int base = transmitted ? kTtUnscattered : kRdUnscattered;
                const int total_cell = transmitted ? kTtTotal : kRdTotal;
                const int overflow = transmitted ? kTtOverflow : kRdOverflow;
                // Rd(r), Rd_single(r), Rd_multiple(r) follow each other (so do the Tt arrays).
                const int all = transmitted ? kTtR : kRdR;
                for (int scatters = 0; scatters < 3; ++scatters) {  // r = 0.5: bin 0
                    record.Exit(transmitted, {0.5, 0.0, 0.0}, 1.0, w, scatters, 1.0);
                    expect(total_cell, w);
                    expect(base + scatters, w);
                    expect(layout.ArrayIndex(static_cast<ArrayCell>(all), 0), w);
                    if (scatters > 0)
                        expect(layout.ArrayIndex(static_cast<ArrayCell>(all + scatters), 0), w);
                }
                record.Exit(transmitted, {0.0, 2.0, 0.0}, 1.0, w, 2, 1.0);  // beyond r_max
                expect(total_cell, w);
                expect(base + 2, w);
                expect(overflow, w);
            }
        }
        record.Specular(w);
        expect(kRSpecular, w);
        record.Absorbed(0) += 2 * w;
        expect(layout.AbsorbedIndex(0), 2 * w);
        expect(kAbsorbedTotal, 2 * w);
        record.RouletteGain(-w);
        expect(kRouletteGain, -w);
        record.Lost(w);
        expect(kLost, w);
        record.Finish(t, 1);
        for (int cell = 0; cell < layout.Cells(); ++cell) {
            const double x = total[static_cast<std::size_t>(cell)];
            REQUIRE(x != 0.0);  // every cell touched: the case under test
            reference[static_cast<std::size_t>(cell)].Add(x);
        }
    }
    REQUIRE(t.photons() == 3);
    for (int cell = 0; cell < layout.Cells(); ++cell) {
        INFO("cell " << cell);
        CHECK(t.Cell(cell) == reference[static_cast<std::size_t>(cell)]);
    }
}
