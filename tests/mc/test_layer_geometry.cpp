// The plane-parallel geometry behind the generic interface (mc/layer_geometry.h): distances,
// normals, indices and neighbours at every plane, entry from above, and the max-distance query.
#include <catch2/catch.hpp>
#include <cmath>

#include "mc/layer_geometry.h"

using namespace sssval::mc;

namespace {

LayerGeometry ThreeLayers() {
    LayerStack s;
    s.n_above = 1.0;
    s.n_below = 1.2;
    s.layers = {Layer{0.1, 1.0, 0.0, 1.4, 0.5}, Layer{0.2, 2.0, 0.5, 1.5, 1.0},
                Layer{0.3, 3.0, 0.9, 1.33, 2.0}};
    s.Validate();
    return LayerGeometry(s);
}

}  // namespace

TEST_CASE("Layer geometry reports each plane with its normal, indices and neighbour",
          "[mc][geometry]") {
    const LayerGeometry g = ThreeLayers();
    REQUIRE(g.Regions() == 3);
    const double c = std::sqrt(0.5);
    // Down from z = 0.7 in layer 1 (top 0.5, bottom 1.5) at 45 degrees: 0.8 / cos to z = 1.5.
    Interface hit = g.NextInterface({0, 0, 0.7}, {c, 0, c}, 1);
    CHECK(hit.distance == Approx(0.8 / c).epsilon(1e-15));
    CHECK(hit.normal.z == 1.0);
    CHECK(hit.n_here == 1.5);
    CHECK(hit.n_beyond == 1.33);
    CHECK(hit.beyond == 2);
    // Up from the same point: 0.2 / cos to z = 0.5, into layer 0.
    hit = g.NextInterface({0, 0, 0.7}, {c, 0, -c}, 1);
    CHECK(hit.distance == Approx(0.2 / c).epsilon(1e-14));
    CHECK(hit.normal.z == -1.0);
    CHECK(hit.n_beyond == 1.4);
    CHECK(hit.beyond == 0);
    // The top layer's upper plane leads outside (reflectance), the last one's lower plane too.
    hit = g.NextInterface({0, 0, 0.1}, {0, 0, -1}, 0);
    CHECK(hit.beyond == kOutsideTop);
    CHECK(hit.n_beyond == 1.0);
    hit = g.NextInterface({0, 0, 3.0}, {0, 0, 1}, 2);
    CHECK(hit.beyond == kOutsideBottom);
    CHECK(hit.n_beyond == 1.2);
    CHECK(hit.distance == Approx(0.5).epsilon(1e-15));
    // Parallel to the planes: no interface ever.
    CHECK(g.NextInterface({0, 0, 1.0}, {1, 0, 0}, 1).distance == sssval::kInfinity);
    // A position rounded a hair past its plane gives distance 0, never a negative one.
    CHECK(g.NextInterface({0, 0, 0.5 - 1e-17}, {0, 0, -1}, 1).distance == 0.0);
}

TEST_CASE("Layer geometry entry from above and the max-distance query", "[mc][geometry]") {
    const LayerGeometry g = ThreeLayers();
    const Interface in = g.NextInterface({0.3, 0, -2.0}, {0, 0, 1}, kOutsideTop);
    CHECK(in.distance == 2.0);
    CHECK(in.beyond == 0);
    CHECK(in.n_here == 1.0);
    CHECK(in.n_beyond == 1.4);
    // Within: a free path that stays inside the layer reports no interface; one that crosses
    // reports the same interface as NextInterface.
    CHECK(g.NextInterfaceWithin({0, 0, 0.7}, {0, 0, 1}, 1, 0.5).distance == sssval::kInfinity);
    const Interface crossing = g.NextInterfaceWithin({0, 0, 0.7}, {0, 0, 1}, 1, 0.9);
    CHECK(crossing.distance == Approx(0.8).epsilon(1e-15));
    CHECK(crossing.beyond == 2);
    // Semi-infinite last layer: never a bottom plane.
    LayerStack half;
    half.layers = {Layer{0.1, 1.0, 0.0, 1.3, sssval::kInfinity}};
    const LayerGeometry h(half);
    CHECK(h.NextInterface({0, 0, 5.0}, {0, 0, 1}, 0).distance == sssval::kInfinity);
    CHECK(h.NextInterfaceWithin({0, 0, 5.0}, {0, 0, 1}, 0, 1e300).distance == sssval::kInfinity);
    CHECK(h.MediumOf(0).inv_sigma_t == Approx(1 / 1.1).epsilon(1e-15));
}

TEST_CASE("Each layer's kernel medium is its Medium with the derived quantities precomputed",
          "[mc][geometry]") {
    const LayerGeometry g = ThreeLayers();
    // Layer 1 of ThreeLayers: sigma_a 0.2, sigma_s 2.0, g 0.5, n 1.5.
    const KernelMedium& m = g.MediumOf(1);
    CHECK(m.sigma_a == 0.2);
    CHECK(m.sigma_s == 2.0);
    CHECK(m.sigma_t == 0.2 + 2.0);
    CHECK(m.inv_sigma_t == 1.0 / (0.2 + 2.0));
    CHECK(m.albedo == 2.0 / (0.2 + 2.0));
    CHECK(m.g == 0.5);
    CHECK(m.n == 1.5);
    const sssval::Medium back = m.Coefficients();
    CHECK((back.sigma_a == 0.2 && back.sigma_s == 2.0 && back.g == 0.5 && back.n == 1.5));
    // A clear region: no collision ever (an infinite free path), nothing scattered.
    const KernelMedium clear(sssval::Medium{0.0, 0.0, 0.0, 1.0});
    CHECK(clear.inv_sigma_t == sssval::kInfinity);
    CHECK(clear.albedo == 0.0);
}

TEST_CASE("A layer is checked by Medium::Validate, its message prefixed with the layer",
          "[mc][geometry]") {
    LayerStack s;
    s.layers = {Layer{0.1, 1.0, 0.0, 1.4, 0.5}, Layer{0.1, 1.0, 0.0, 1.4, sssval::kInfinity}};
    s.layers[1].g = 1.0;
    CHECK_THROWS_WITH(s.Validate(), "layers[1].g = 1: must satisfy |g| < 1");
    s.layers[1].g = 0.0;
    s.layers[0].sigma_a = 0.0;
    s.layers[0].sigma_s = 2e6;
    CHECK_THROWS_WITH(s.Validate(),
                      "layers[0].sigma_a + layers[0].sigma_s = 2000000: must be <= 1e+06 mm^-1 "
                      "(a mean free path of 1 nm; the documented range)");
}
