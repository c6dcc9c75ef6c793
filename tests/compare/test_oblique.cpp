// The oblique comparison (compare/oblique.h) on synthetic maps with known answers.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "compare/oblique.h"
#include "core/quadrature.h"
#include "diffusion/profile.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// A map whose cells hold a model's exact cell averages (nested adaptive quadrature, not the
// comparison's Gauss-Legendre rule) times t, with a small standard error.
McXyMap ExactMap(const Profile& profile, double theta, double t, int bins, double half_width) {
    McXyMap map;
    map.bins = bins;
    map.half_width = half_width;
    for (int i = 0; i <= bins; ++i)
        map.edges.push_back(-half_width + i * (2.0 * half_width / bins));
    for (int iy = 0; iy < bins; ++iy)
        for (int ix = 0; ix < bins; ++ix) {
            const double x0 = map.edges[ix], x1 = map.edges[ix + 1];
            const double y0 = map.edges[iy], y1 = map.edges[iy + 1];
            auto inner = [&](double y) {
                return Integrate([&](double x) { return profile.ReflectanceAt(x, y, theta).value; },
                                 x0, x1, 1e-9)
                    .value;
            };
            const double avg = Integrate(inner, y0, y1, 1e-8).value / ((x1 - x0) * (y1 - y0));
            map.cells.push_back({t * avg, 1e-6 * t * avg});
        }
    return map;
}

}  // namespace

TEST_CASE("oblique comparison: a map made of a model gives that model no error", "[oblique]") {
    const OpticalParams p = FromReduced(0.05, 1.0, 1.3);  // 1 mfp = 0.952 mm
    const double theta = 60.0 * std::numbers::pi / 180.0;
    const double t = 0.9;
    for (const char* model : {"bd", "dirpole"}) {
        const auto profile = MakeProfile(model, p);
        // Odd bin count: no cell corner on the entry point (bd is smooth there anyway).
        McXyMap map = ExactMap(*profile, theta, t, 9, 4.0);
        map.multiple = map.cells;  // both maps made of the model: "bd" and "bd@total" exact
        const ObliqueComparison c = CompareOblique("synthetic", p, theta, t, map,
                                                   {FindModel(model)}, {0.1, 20.0}, 0.5, 0.05, {});
        // bd: rows bd (against the multiple map) and bd@total; dirpole: one row, the total.
        REQUIRE(c.rows.size() == (std::string(model) == "bd" ? 2u : 1u));
        for (const ObliqueRow& row : c.rows) {
            CAPTURE(model, row.pairing.id, row.metrics.total_error, row.metrics.l1);
            REQUIRE(row.error.empty());
            // The 4x4 Gauss-Legendre cell rule against nested adaptive quadrature: smooth
            // cells, so both agree to ~1e-5; 1e-3 leaves room for the cell at the entry point.
            CHECK(std::abs(row.metrics.total_error) < 1e-3);
            CHECK(row.metrics.l1 < 1e-3);
            CHECK(row.directional == (std::string(model) == "dirpole"));
            CHECK_THAT(row.metrics.forward_share, WithinAbs(c.mc_forward_share, 1e-4));
        }
        CHECK_THAT(c.mc_single_share, WithinRel(0.1, 1e-15));
    }
}

TEST_CASE("oblique comparison: like for like, M against the multiple map, M@total the whole",
          "[oblique]") {
    // A whole map of the model's cells / 0.6 and a multiply scattered map of the model's
    // cells: row bd (multiple) is exact, row bd@total has the total error 0.6 - 1 and, every
    // cell below the map by the same factor, the L1 0.4 (docs/rendering.md#like-for-like-pairs).
    const OpticalParams p = FromReduced(0.05, 1.0, 1.3);
    const double theta = 60.0 * std::numbers::pi / 180.0;
    const auto bd = MakeProfile("bd", p);
    McXyMap map = ExactMap(*bd, theta, 1.0, 9, 4.0);
    map.multiple = map.cells;
    for (mc::Estimate& e : map.cells) e.mean /= 0.6;
    const ObliqueComparison c =
        CompareOblique("split", p, theta, 1.0, map, {FindModel("bd")}, {0.1, 20.0}, 0.5, 0.2, {});
    REQUIRE(c.rows.size() == 2);
    CHECK(c.rows[0].pairing.id == "bd");
    CHECK(c.rows[0].pairing.tally == McTally::kMultiple);
    CHECK(c.rows[0].metrics.l1 < 1e-3);
    CHECK(c.rows[1].pairing.id == "bd@total");
    CHECK(c.rows[1].pairing.tally == McTally::kTotal);
    CHECK_THAT(c.rows[1].metrics.total_error, WithinAbs(-0.4, 1e-3));
    CHECK_THAT(c.rows[1].metrics.l1, WithinAbs(0.4, 1e-3));
    // The same cells in both rows; the CSVs carry the model once and both MC maps.
    CHECK(c.rows[0].cells == c.rows[1].cells);
    const std::string csv = FormatObliqueMapCsv(c, "test");
    CHECK(csv.find("x_lo,x_hi,y_lo,y_hi,mc,mc_stderr,mc_multiple,mc_multiple_stderr,bd\n") !=
          std::string::npos);
    CHECK(FormatObliqueTable(c).find("bd@total      total") != std::string::npos);
    // Without the multiply scattered map the bd row is not compared, and says why.
    map.multiple.clear();
    const ObliqueComparison d =
        CompareOblique("whole", p, theta, 1.0, map, {FindModel("bd")}, {0.1, 20.0}, 0.5, 0.2, {});
    REQUIRE(d.rows.size() == 2);
    CHECK_THAT(d.rows[0].error, Catch::Matchers::Contains("no multiply scattered map"));
    CHECK(d.rows[1].error.empty());
}

TEST_CASE("oblique comparison: forward shares, errors and left-out rows", "[oblique]") {
    const OpticalParams p = FromReduced(0.05, 1.0, 1.3);
    const double theta = 60.0 * std::numbers::pi / 180.0;
    const auto dirpole = MakeProfile("dirpole", p);
    const McXyMap map = ExactMap(*dirpole, theta, 1.0, 9, 4.0);
    const ObliqueComparison c = CompareOblique(
        "synthetic", p, theta, 1.0, map, {FindModel("bd"), FindModel("ss"), FindModel("dirpole")},
        {0.1, 20.0}, 0.5, 0.0, {});
    // ss (single scattering only) has no oblique form: left out; bd's multiple row has no
    // multiply scattered map here (not compared), its bd@total row has the whole one.
    REQUIRE(c.rows.size() == 3);
    CHECK(c.rows[0].pairing.id == "bd");
    CHECK_FALSE(c.rows[0].error.empty());
    CHECK(c.rows[1].pairing.id == "bd@total");
    CHECK(c.rows[2].pairing.id == "dirpole");
    // A radial model on a grid symmetric about x = 0 puts half its light forward, exactly up to
    // rounding; the directional model (and this map made of it) more (0.514 here: the map's
    // outer cells, where the model is nearly symmetric, hold most of the light).
    CHECK_THAT(c.rows[1].metrics.forward_share, WithinAbs(0.5, 1e-12));
    CHECK(c.rows[2].metrics.forward_share > 0.505);
    CHECK_THAT(c.mc_forward_share, WithinAbs(c.rows[2].metrics.forward_share, 1e-4));
    // A map scaled by 2 against the same model: total error -50 %, L1 50 %.
    McXyMap doubled = map;
    for (mc::Estimate& e : doubled.cells) e.mean *= 2.0;
    const ObliqueComparison d = CompareOblique("doubled", p, theta, 1.0, doubled,
                                               {FindModel("dirpole")}, {0.1, 20.0}, 0.5, 0.0, {});
    CHECK_THAT(d.rows[0].metrics.total_error, WithinAbs(-0.5, 1e-3));
    CHECK_THAT(d.rows[0].metrics.l1, WithinAbs(0.5, 1e-3));
    CHECK_THROWS_AS(
        CompareOblique("bad", p, 2.0, 1.0, map, {FindModel("bd")}, {0.1, 20.0}, 0.5, 0.0, {}),
        std::invalid_argument);
}
