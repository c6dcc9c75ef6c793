// MeshGeometry (scene/mesh_geometry.h): the interface answers on a box, and the proof that the
// transport kernel in a big mesh box is the plane-parallel slab
// (docs/rendering.md#2-mc-ground-truth, identity 3): Rd, Tt and Rd(r) within 4 sigma bin by bin,
// for g 0 and 0.9, eta 1 and 1.4.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "kernel_run.h"
#include "mc/layer_geometry.h"
#include "mc/results.h"
#include "scene/mesh_geometry.h"
#include "scene/procedural.h"

using namespace sssval;
using namespace sssval::scene;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

Medium MakeMedium(double sigma_a, double sigma_s, double g, double n) {
    return Medium{sigma_a, sigma_s, g, n};
}

// A box of the given width and thickness with its top face on z = 0, centred on the z axis.
TriangleMesh SlabBox(double width, double thickness) {
    Shape s;
    s.kind = Shape::Kind::kBox;
    s.size = {width, width, thickness};
    Transform t;
    t.translate = {0.0, 0.0, 0.5 * thickness};
    return BuildShape(s, t);
}

const Vec3 kUp{0.0, 0.0, -1.0};  // the light comes from z < 0, as in the layer geometry

}  // namespace

TEST_CASE("mesh geometry: faces, normals into the region beyond, ports by the up vector",
          "[scene]") {
    const MeshGeometry g(SlabBox(10.0, 2.0), MakeMedium(0.1, 1.0, 0.5, 1.4), kUp, 1.2);
    REQUIRE(g.Regions() == 1);
    CHECK(g.MediumOf(0).sigma_t == Approx(1.1).epsilon(1e-15));
    CHECK(g.MediumOf(0).albedo == Approx(1.0 / 1.1).epsilon(1e-15));
    // Entering from above, starting on the face: distance 0, normal into the medium (+z).
    mc::Interface i = g.NextInterface({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, mc::kOutsideTop);
    CHECK(i.distance == 0.0);
    CHECK(i.normal.z == 1.0);
    CHECK(i.beyond == 0);
    CHECK(i.n_here == 1.2);
    CHECK(i.n_beyond == 1.4);
    // Up from inside: the top face, outward normal -z, reflectance port.
    i = g.NextInterface({1.0, 2.0, 0.5}, {0.0, 0.0, -1.0}, 0);
    CHECK(i.distance == 0.5);
    CHECK(i.normal.z == -1.0);
    CHECK(i.beyond == mc::kOutsideTop);
    CHECK(i.n_here == 1.4);
    CHECK(i.n_beyond == 1.2);
    // Down: the bottom face, transmittance port.
    i = g.NextInterface({1.0, 2.0, 0.5}, {0.0, 0.0, 1.0}, 0);
    CHECK(i.distance == 1.5);
    CHECK(i.beyond == mc::kOutsideBottom);
    // Sideways: a side face (dot(n, up) = 0) counts as the top.
    i = g.NextInterface({1.0, 2.0, 0.5}, {1.0, 0.0, 0.0}, 0);
    CHECK(i.distance == 4.0);
    CHECK(i.normal.x == 1.0);
    CHECK(i.beyond == mc::kOutsideTop);
    // Within: nothing within a free path of 1.4, the bottom within 1.6.
    CHECK(g.NextInterfaceWithin({1.0, 2.0, 0.5}, {0.0, 0.0, 1.0}, 0, 1.4).distance == kInfinity);
    CHECK(g.NextInterfaceWithin({1.0, 2.0, 0.5}, {0.0, 0.0, 1.0}, 0, 1.6).distance == 1.5);
    // A beam missing the box enters nothing.
    CHECK(g.NextInterface({0.0, 20.0, -1.0}, {0.0, 0.0, 1.0}, mc::kOutsideTop).distance ==
          kInfinity);
}

TEST_CASE("mesh geometry rejects open meshes and bad values with one line", "[scene]") {
    TriangleMesh open = SlabBox(10.0, 1.0);
    open.name = "slab";
    open.triangles.pop_back();
    const Medium m = MakeMedium(0.1, 1.0, 0.0, 1.4);
    CHECK_THROWS_WITH(MeshGeometry(open, m, kUp), StartsWith("slab: open mesh: edge ("));
    // A medium is validated where it is read; an invalid one here is the caller's bug.
    CHECK_THROWS_WITH(MeshGeometry(SlabBox(1, 1), MakeMedium(0.1, 1.0, 1.0, 1.4), kUp),
                      "MeshGeometry: an unvalidated medium: g = 1: must satisfy |g| < 1");
    CHECK_THROWS_WITH(MeshGeometry(SlabBox(1, 1), MakeMedium(-1, 1.0, 0.0, 1.4), kUp),
                      "MeshGeometry: an unvalidated medium: sigma_a = -1: must be finite and >= 0");
    bool bad_input = false, bug = false;
    try {
        MeshGeometry(SlabBox(1, 1), MakeMedium(-1, 1.0, 0.0, 1.4), kUp);
    } catch (const BadInput&) {
        bad_input = true;
    } catch (const std::logic_error&) {
        bug = true;  // reported as an internal error, not as the user's bad input
    }
    CHECK((bug && !bad_input));
    CHECK_THROWS_WITH(MeshGeometry(SlabBox(1, 1), m, Vec3{}),
                      "up = (0, 0, 0): must be a nonzero finite vector");
    CHECK_THROWS_WITH(MeshGeometry(SlabBox(1, 1), m, kUp, 0.0),
                      "n_outside = 0: must be finite and > 0");
}

namespace {

struct SlabCase {
    double g, eta;
};

// mu_t = 10 / mm (mfp 0.1 mm), albedo 0.99, thickness 0.5 mm (5 mfp); the box is 40 mm wide
// (400 mfp). Rd(r) in 20 bins of 0.05 mm.
mc::SimulationConfig SlabConfig(const SlabCase& c, std::uint64_t seed) {
    mc::SimulationConfig config;
    config.stack.layers = {mc::Layer{0.1, 9.9, c.g, c.eta, 0.5}};
    config.tallies.radial = {1.0, 20};
    config.seed = seed;
    config.Validate();
    return config;
}

// Compares the mesh box with the layer slab, two independent runs (different seeds), each
// quantity within k sigma of the difference; returns the number of comparisons made.
int CompareWithSlab(const SlabCase& c, std::uint64_t photons, double k) {
    const mc::SimulationConfig layer_config = SlabConfig(c, 1);
    const mc::SimulationConfig mesh_config = SlabConfig(c, 2);
    const mc::LayerGeometry layers(layer_config.stack);
    const MeshGeometry box(SlabBox(40.0, 0.5), MakeMedium(0.1, 9.9, c.g, c.eta), kUp);
    const mc::Results a =
        mc::Summarize(test::RunKernel(layers, layer_config, 0, photons), layer_config);
    const mc::Results b = mc::Summarize(test::RunKernel(box, mesh_config, 0, photons), mesh_config);
    int comparisons = 0;
    auto compare = [&](const char* what, int bin, const mc::Estimate& x, const mc::Estimate& y) {
        ++comparisons;
        const double sigma = std::hypot(x.std_error, y.std_error);
        INFO("g " << c.g << " eta " << c.eta << " " << what << " bin " << bin << ": layer "
                  << x.mean << " +- " << x.std_error << ", mesh " << y.mean << " +- "
                  << y.std_error);
        CHECK(std::abs(x.mean - y.mean) <= k * sigma);
    };
    compare("Rd", -1, a.rd_total, b.rd_total);
    compare("Tt", -1, a.tt_total, b.tt_total);
    for (std::size_t i = 0; i < a.rd.size(); ++i)
        compare("Rd(r)", static_cast<int>(i), a.rd[i], b.rd[i]);
    CHECK(b.lost.mean == 0.0);  // no photon leaked out of the box or was stopped
    std::printf(
        "mesh box vs slab g %.1f eta %.1f (%llu photons): Rd %.5f +- %.5f vs %.5f +- %.5f,"
        " Tt %.5f +- %.5f vs %.5f +- %.5f\n",
        c.g, c.eta, static_cast<unsigned long long>(photons), b.rd_total.mean, b.rd_total.std_error,
        a.rd_total.mean, a.rd_total.std_error, b.tt_total.mean, b.tt_total.std_error,
        a.tt_total.mean, a.tt_total.std_error);
    return comparisons;
}

}  // namespace

TEST_CASE("kernel in a mesh box = kernel in the layer slab (quick, g 0, eta 1.4)", "[scene]") {
    // 22 comparisons at 4 sigma: Sidak family-wise false-failure rate 1 - (1 - 6.3e-5)^22 =
    // 1.4e-3 (for a fresh seed; the seeds here are fixed).
    CHECK(CompareWithSlab({0.0, 1.4}, 20000, 4.0) == 22);
}

TEST_CASE("kernel in a mesh box = kernel in the layer slab (g 0 and 0.9, eta 1 and 1.4)",
          "[scene][slow]") {
    // 4 cases x 22 comparisons at 4 sigma: Sidak family-wise false-failure rate
    // 1 - (1 - 6.3e-5)^88 = 5.6e-3.
    int comparisons = 0;
    for (const SlabCase c :
         {SlabCase{0.0, 1.0}, SlabCase{0.0, 1.4}, SlabCase{0.9, 1.0}, SlabCase{0.9, 1.4}})
        comparisons += CompareWithSlab(c, 200000, 4.0);
    CHECK(comparisons == 88);
}

TEST_CASE("same seed: the mesh box retraces the layer slab's photons bit for bit", "[scene]") {
    // The box's faces are axis-aligned with exact unit normals, so the double distance on a
    // face, dot(v0 - o, n) / dot(d, n), is the layer geometry's (z_plane - z) / d_z to the last
    // bit; with the same random numbers every history is the same, and so is the tally. A
    // sharper check than the statistical one (which uses independent seeds).
    for (const SlabCase c :
         {SlabCase{0.0, 1.0}, SlabCase{0.0, 1.4}, SlabCase{0.9, 1.0}, SlabCase{0.9, 1.4}}) {
        const mc::SimulationConfig config = SlabConfig(c, 3);
        const mc::LayerGeometry layers(config.stack);
        const MeshGeometry box(SlabBox(40.0, 0.5), MakeMedium(0.1, 9.9, c.g, c.eta), kUp);
        INFO("g " << c.g << " eta " << c.eta);
        CHECK(test::RunKernel(box, config, 0, 5000) == test::RunKernel(layers, config, 0, 5000));
    }
}

TEST_CASE("the clearance shortcut changes nothing: same tally with and without it", "[scene]") {
    // A sphere of 5 mfp (the rendering medium), photons entering at its top: the shortcut must
    // only skip queries whose answer is "no face within the free path".
    mc::SimulationConfig config;
    config.stack.layers = {mc::Layer{0.01, 0.99, 0.0, 1.3, kInfinity}};
    config.tallies.radial = {5.0, 50};
    Shape s;
    s.kind = Shape::Kind::kSphere;
    s.radius = 5.0;
    Transform t;
    t.translate = {0.0, 0.0, 5.0};
    const TriangleMesh sphere = BuildShape(s, t);
    const Medium medium = MakeMedium(0.01, 0.99, 0.0, 1.3);
    const MeshGeometry fast(sphere, medium, kUp, 1.0, QueryShortcuts::kClearance);
    const MeshGeometry plain(sphere, medium, kUp, 1.0, QueryShortcuts::kNone);
    const mc::Tally a = test::RunKernel(fast, config, 0, 3000);
    const mc::Tally b = test::RunKernel(plain, config, 0, 3000);
    CHECK(a == b);
    CHECK(a.events() > 30000u);  // the photons did walk inside
}

TEST_CASE("non-finite rays hit nothing", "[scene]") {
    const MeshGeometry g(SlabBox(10.0, 2.0), MakeMedium(0.1, 1.0, 0.0, 1.4), kUp);
    const double nan = std::nan("");
    CHECK(g.NextInterface({nan, 0.0, 1.0}, {0.0, 0.0, 1.0}, 0).distance == kInfinity);
    CHECK(g.NextInterface({0.0, 0.0, 1.0}, {nan, 0.0, 1.0}, 0).distance == kInfinity);
    CHECK_FALSE(g.Scene().Occluded({0.0, 0.0, 1.0}, {0.0, nan, 1.0}, 1.0, Facing::kAny));
}
