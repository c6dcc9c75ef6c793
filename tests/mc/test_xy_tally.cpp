// The Rd(x, y) map of an oblique pencil beam (the tally the oblique comparison of
// `sssval compare --incidence-angle` reads, compare/oblique.h): bitwise the same for any
// thread count, mirror-symmetric about the plane of incidence within its standard errors, and
// brighter downstream of the beam.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "mc/results.h"
#include "mc/simulation.h"
#include "tests/support/tolerances.h"

using namespace sssval::mc;

namespace {

SimulationConfig ObliqueHalfSpace() {
    SimulationConfig c;
    c.stack.layers = {Layer{0.05, 1.0, 0.0, 1.3, sssval::kInfinity}};
    c.source.polar_angle = 60.0 * std::numbers::pi / 180.0;
    c.tallies.radial = {10.0, 20};
    c.tallies.xy_bins = 10;
    c.tallies.xy_half_width = 5.0;
    c.seed = 31;
    return c;
}

}  // namespace

TEST_CASE("Rd(x, y) of an oblique beam is bitwise the same for 1 and 3 threads", "[mc][xy]") {
    const SimulationConfig c = ObliqueHalfSpace();
    const std::uint64_t n = 2 * kChunkPhotons + 5;
    const Tally one = Simulate(c, 0, n, 1);
    CHECK(Simulate(c, 0, n, 3) == one);
}

TEST_CASE("Rd(x, y) of an oblique beam: mirror symmetry in y, forward excess in x", "[mc][xy]") {
    const SimulationConfig c = ObliqueHalfSpace();
    const Results r = Summarize(Simulate(c, 0, 100000, 0), c);
    const int n = c.tallies.xy_bins;
    REQUIRE(static_cast<int>(r.rd_xy.size()) == n);
    // (ix, iy) against (ix, n-1-iy): 50 independent pairs; Sidak-corrected so that the
    // family-wise false-failure rate is 1e-4.
    const double k = sssval::test::SidakSigmaBound(1e-4, n * n / 2);
    double forward = 0.0, backward = 0.0, var_f = 0.0, var_b = 0.0, sum = 0.0;
    for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
            const Estimate& a = r.rd_xy[iy][ix];
            if (iy < n / 2) {
                const Estimate& b = r.rd_xy[n - 1 - iy][ix];
                CAPTURE(ix, iy, a.mean, b.mean);
                CHECK(std::abs(a.mean - b.mean) <= k * std::hypot(a.std_error, b.std_error));
            }
            (ix < n / 2 ? backward : forward) += a.mean;
            (ix < n / 2 ? var_b : var_f) += a.std_error * a.std_error;  // cells nearly independent
            sum += a.mean;
        }
    // The refracted beam travels towards +x: more light leaves downstream. At 60 degrees in
    // this medium the excess is tens of standard errors (a 5 sigma bound: false failure ~3e-7).
    CHECK(forward - backward > 5.0 * std::sqrt(var_f + var_b));
    // The map holds part of the diffuse reflectance: at most all of it (cell area 1 mm^2).
    CHECK(sum * 1.0 <= r.rd_total.mean + 5.0 * r.rd_total.std_error);
    CHECK(sum > 0.5 * r.rd_total.mean);
}

// tallies.xy_multiple: a second map of the multiply scattered light on the same cells (what the
// oblique comparison pairs with the multiple-scattering models, docs/formulas.md section 20).
TEST_CASE("Rd(x, y) of the multiply scattered light: a part of every cell, summing to Rd_multiple",
          "[mc][xy]") {
    SimulationConfig c = ObliqueHalfSpace();
    // A map wide enough (+-40 mm, 40 transport mean free paths at albedo 0.95) that the light
    // outside it is negligible, so its sum is the whole multiply scattered reflectance.
    c.stack.layers = {Layer{0.05, 0.95, 0.0, 1.3, sssval::kInfinity}};
    c.tallies.xy_bins = 16;
    c.tallies.xy_half_width = 40.0;
    c.tallies.xy_multiple = true;
    const std::uint64_t n = 2 * kChunkPhotons + 5;
    const Tally one = Simulate(c, 0, n, 1);
    CHECK(Simulate(c, 0, n, 3) == one);  // bitwise for any thread count
    // Lossless through the checkpoint JSON, layout included.
    CHECK(Tally::FromJson(one.ToJson()) == one);
    CHECK(one.ToJson()["layout"]["xy_multiple"] == true);
    const Results r = Summarize(one, c);
    const int bins = c.tallies.xy_bins;
    REQUIRE(static_cast<int>(r.rd_xy_multiple.size()) == bins);
    const double area = std::pow(2.0 * c.tallies.xy_half_width / bins, 2);
    double all = 0.0, multiple = 0.0;
    for (int iy = 0; iy < bins; ++iy)
        for (int ix = 0; ix < bins; ++ix) {
            // Per photon the multiple part of a cell is at most its whole, and rounding to
            // fixed point is monotone: exact, up to the final division's rounding.
            CHECK(r.rd_xy_multiple[iy][ix].mean <= r.rd_xy[iy][ix].mean * (1 + 1e-15));
            all += r.rd_xy[iy][ix].mean * area;
            multiple += r.rd_xy_multiple[iy][ix].mean * area;
        }
    // Sample means over the same photons, so these hold exactly (up to double rounding, 1e-12):
    // the light outside the map (|x| or |y| > 40 mm) is part of the light beyond the radial
    // tally's r_max = 10 mm, its overflow; the whole map less its multiple part is the singly
    // scattered light in the map (a half-space reflects nothing unscattered).
    const double overflow = r.rd_overflow.mean + 1e-12;
    CHECK(r.rd_total.mean - all >= -1e-12);
    CHECK(r.rd_total.mean - all <= overflow);
    CHECK(r.rd_multiple.mean - multiple >= -1e-12);
    CHECK(r.rd_multiple.mean - multiple <= overflow);
    CHECK(r.rd_single.mean - (all - multiple) >= -1e-12);
    CHECK(r.rd_single.mean - (all - multiple) <= overflow);
    CHECK(all - multiple > 0.0);
    // Off by default: no second map, and the layout (so the checkpoint text) is unchanged.
    SimulationConfig off = c;
    off.tallies.xy_multiple = false;
    CHECK(LayoutFor(off.tallies, 1).Cells() + bins * bins == LayoutFor(c.tallies, 1).Cells());
    CHECK_FALSE(Simulate(off, 0, 64, 1).ToJson()["layout"].contains("xy_multiple"));
    // Without a map it is refused, naming the key.
    SimulationConfig bad = ObliqueHalfSpace();
    bad.tallies.xy_bins = 0;
    bad.tallies.xy_multiple = true;
    CHECK_THROWS_WITH(bad.tallies.Validate(), Catch::Contains("tallies.xy_multiple"));
}
