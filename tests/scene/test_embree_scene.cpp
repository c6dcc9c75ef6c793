// EmbreeScene (scene/embree_scene.h): double distances and normals on the reported triangle,
// the facing filter and the self-intersection rule, against exact references (planes, a
// brute-force double ray-triangle test over every triangle, the analytic sphere).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "mc/fresnel_boundary.h"
#include "scene/embree_scene.h"
#include "scene/procedural.h"

using namespace sssval::scene;
using sssval::kInfinity;
using sssval::Vec3;

namespace {

TriangleMesh Make(Shape::Kind kind, int resolution = 0, const Transform& t = {}) {
    Shape s;
    s.kind = kind;
    s.resolution = resolution;
    if (kind == Shape::Kind::kTorus) {
        s.radius = 1.0;
        s.minor_radius = 0.4;
    }
    return BuildShape(s, t);
}

Vec3 UniformDirection(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double z = 2.0 * u(rng) - 1.0;
    const double phi = 2.0 * std::numbers::pi * u(rng);
    const double s = std::sqrt(1.0 - z * z);
    return {s * std::cos(phi), s * std::sin(phi), z};
}

// Exact reference: the nearest triangle along the ray in double (Moller-Trumbore [Moller &
// Trumbore 1997]), accepting only the given facing.
double BruteForce(const TriangleMesh& m, const Vec3& o, const Vec3& d, Facing facing) {
    double best = kInfinity;
    for (const auto& t : m.triangles) {
        const Vec3& a = m.vertices[t[0]];
        const Vec3 e1 = m.vertices[t[1]] - a, e2 = m.vertices[t[2]] - a;
        const double c = Dot(d, Cross(e1, e2));
        if (facing == Facing::kLeaving && !(c > 0.0)) continue;
        if (facing == Facing::kEntering && !(c < 0.0)) continue;
        const Vec3 p = Cross(d, e2);
        const double det = Dot(e1, p);
        if (det == 0.0) continue;
        const Vec3 s = o - a;
        const double u = Dot(s, p) / det;
        if (u < 0.0 || u > 1.0) continue;
        const Vec3 q = Cross(s, e1);
        const double v = Dot(d, q) / det;
        if (v < 0.0 || u + v > 1.0) continue;
        const double dist = Dot(e2, q) / det;
        if (dist >= 0.0 && dist < best) best = dist;
    }
    return best;
}

}  // namespace

TEST_CASE("box: exact double distances and outward normals, by facing", "[scene]") {
    Shape s;
    s.kind = Shape::Kind::kBox;
    s.size = {2.0, 2.0, 2.0};
    EmbreeScene scene;
    REQUIRE(scene.AddMesh(BuildShape(s, {})) == 0);
    scene.Commit();
    const Vec3 down{0.0, 0.0, 1.0};
    // From outside: the face z = -1 at distance 4 exactly, entering, normal (0, 0, -1).
    SurfaceHit h = scene.Intersect({0.3, 0.2, -5.0}, down, kInfinity, Facing::kEntering);
    REQUIRE(h.Found());
    CHECK(h.object == 0);
    CHECK(h.distance == 4.0);
    CHECK(h.normal.z == -1.0);
    // Leaving only: the entering face is skipped, the far face z = +1 is at 6.
    h = scene.Intersect({0.3, 0.2, -5.0}, down, kInfinity, Facing::kLeaving);
    REQUIRE(h.Found());
    CHECK(h.distance == Approx(6.0).epsilon(1e-15));
    CHECK(h.normal.z == 1.0);
    // From the centre, leaving.
    h = scene.Intersect({0.1, -0.7, 0.0}, down, kInfinity, Facing::kLeaving);
    CHECK(h.distance == Approx(1.0).epsilon(1e-15));
    // tfar: nothing within 0.9, the face within 1.1.
    CHECK_FALSE(scene.Intersect({0.1, -0.7, 0.0}, down, 0.9, Facing::kLeaving).Found());
    CHECK(scene.Intersect({0.1, -0.7, 0.0}, down, 1.1, Facing::kLeaving).Found());
    // A ray starting on the face it enters (a beam's footprint) finds it at distance 0.
    h = scene.Intersect({0.0, 0.0, -1.0}, down, kInfinity, Facing::kEntering);
    REQUIRE(h.Found());
    CHECK(h.distance == 0.0);
    CHECK(h.normal.z == -1.0);
    // Occlusion with the same rules.
    CHECK(scene.Occluded({0.0, 0.0, -5.0}, down, 4.5, Facing::kEntering));
    CHECK_FALSE(scene.Occluded({0.0, 0.0, -5.0}, down, 3.5, Facing::kEntering));
    CHECK_FALSE(scene.Occluded({0.0, 0.0, -5.0}, {0.0, 0.0, -1.0}, kInfinity, Facing::kAny));
}

TEST_CASE("the thread's query count: one per query that reaches Embree", "[scene]") {
    EmbreeScene scene;
    scene.AddMesh(Make(Shape::Kind::kBox));
    scene.Commit();
    const std::uint64_t before = EmbreeScene::QueriesOnThisThread();
    const Vec3 down{0.0, 0.0, 1.0};
    CHECK(scene.Intersect({0.0, 0.0, -5.0}, down, kInfinity, Facing::kEntering).Found());
    CHECK_FALSE(scene.Intersect({0.0, 0.0, -5.0}, -down, kInfinity, Facing::kEntering).Found());
    CHECK(scene.Occluded({0.0, 0.0, -5.0}, down, 10.0, Facing::kAny));
    CHECK(EmbreeScene::QueriesOnThisThread() - before == 3);
    // A non-finite ray is answered without Embree: not counted.
    CHECK_FALSE(scene.Intersect({0.0, 0.0, kInfinity}, down, 1.0, Facing::kAny).Found());
    CHECK(EmbreeScene::QueriesOnThisThread() - before == 3);
}

TEST_CASE("object indices follow AddMesh", "[scene]") {
    Transform left, right;
    left.translate = {-3.0, 0.0, 0.0};
    right.translate = {3.0, 0.0, 0.0};
    EmbreeScene scene;
    CHECK(scene.AddMesh(Make(Shape::Kind::kSphere, 4, left)) == 0);
    CHECK(scene.AddMesh(Make(Shape::Kind::kSphere, 4, right)) == 1);
    scene.Commit();
    const Vec3 x{1.0, 0.0, 0.0};
    CHECK(scene.Intersect({-10.0, 0.0, 0.0}, x, kInfinity, Facing::kEntering).object == 0);
    CHECK(scene.Intersect({0.0, 0.0, 0.0}, x, kInfinity, Facing::kEntering).object == 1);
    CHECK(scene.Intersect({0.0, 0.0, 0.0}, -x, kInfinity, Facing::kEntering).object == 0);
    CHECK_FALSE(scene.Intersect({0.0, 5.0, 0.0}, x, kInfinity, Facing::kAny).Found());
}

TEST_CASE("distances equal a brute-force double ray-triangle test", "[scene]") {
    // Random rays from random points in and around a sphere and a torus; Embree only picks
    // the triangle, so the distance is the double one to ~1e-12 of the scene scale (the two
    // references differ only where a ray crosses a shared edge, at the same distance).
    for (const Shape::Kind kind : {Shape::Kind::kSphere, Shape::Kind::kTorus}) {
        const TriangleMesh mesh = Make(kind, kind == Shape::Kind::kSphere ? 8 : 24);
        EmbreeScene scene;
        scene.AddMesh(mesh);
        scene.Commit();
        std::mt19937_64 rng(7);
        std::uniform_real_distribution<double> u(-1.5, 1.5);
        int mismatches = 0, hits = 0;
        for (int i = 0; i < 2000; ++i) {
            const Vec3 o{u(rng), u(rng), 0.5 * u(rng)};
            const Vec3 d = UniformDirection(rng);
            for (const Facing f : {Facing::kEntering, Facing::kLeaving, Facing::kAny}) {
                const double reference = BruteForce(mesh, o, d, f);
                const SurfaceHit h = scene.Intersect(o, d, kInfinity, f);
                if (reference == kInfinity) {
                    if (h.Found()) ++mismatches;
                    continue;
                }
                ++hits;
                if (!h.Found() || std::fabs(h.distance - reference) > 1e-12 * 1.5) ++mismatches;
            }
        }
        CHECK(hits > 1000);
        CHECK(mismatches == 0);
    }
}

TEST_CASE("a fine sphere: distances from the centre within the polyhedron's bounds", "[scene]") {
    // The inscribed polyhedron lies between its smallest face distance r_in and R: a ray from
    // the centre must hit at r_in <= t <= R (+ rounding). With n = 96 (184,320 triangles),
    // 1 - r_in / R is 3.7e-5, so this is a 1e-4 relative agreement with the analytic sphere.
    const double radius = 3.0;
    Transform scale;
    scale.scale = {radius, radius, radius};
    const TriangleMesh mesh = Make(Shape::Kind::kSphere, 96, scale);
    double r_in = radius;
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[t[0]];
        const Vec3 n = Cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a);
        r_in = std::min(r_in, Dot(a, n) / Length(n));
    }
    CHECK(1.0 - r_in / radius < 1e-4);
    EmbreeScene scene;
    scene.AddMesh(mesh);
    scene.Commit();
    std::mt19937_64 rng(11);
    int outside = 0;
    for (int i = 0; i < 20000; ++i) {
        const SurfaceHit h =
            scene.Intersect({}, UniformDirection(rng), kInfinity, Facing::kLeaving);
        if (!h.Found() || h.distance < r_in * (1.0 - 1e-14) || h.distance > radius * (1.0 + 1e-14))
            ++outside;
    }
    CHECK(outside == 0);
}

TEST_CASE("self-intersection: reflected and refracted rays never re-hit their triangle",
          "[scene]") {
    // 10^6 rays per shape: for random points on random triangles, a ray arriving from inside
    // is reflected (stays inside) and refracted out (eta 1.4), and a ray arriving from
    // outside is refracted in; each new ray starts exactly on the triangle's double plane (as
    // the kernel's photons do). Inside rays (kLeaving) must find an exit (closed mesh: no
    // leak) and never their own triangle; outside rays (kEntering) never their own triangle
    // either (and on a convex sphere nothing at all); the reflected ray with the kAny rule
    // (integer-ulp offset) never its own triangle.
    // Leaks: a ray within |cos| ~1e-4 of the surface plane, from an origin whose rounding to
    // float (6e-8 of the scene scale) puts it outside, dips below the surface by less than that
    // rounding before leaving through a neighbour: Embree's float ray never enters. Measured
    // with these uniform directions: 12 in 5e6 inside rays (sphere and torus, 2.5e6 samples);
    // in transport the light reaching a surface is weighted by cos, so grazing reflections
    // there are ~1e-4 times rarer still. The test allows 5 leaks per 10^6 rays, all grazing.
    const int samples = 250000;  // x 4 rays
    for (const Shape::Kind kind : {Shape::Kind::kSphere, Shape::Kind::kTorus}) {
        const TriangleMesh mesh = Make(kind);
        EmbreeScene scene;
        scene.AddMesh(mesh);
        scene.Commit();
        std::mt19937_64 rng(kind == Shape::Kind::kSphere ? 1 : 2);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::uniform_int_distribution<std::uint32_t> pick(
            0, static_cast<std::uint32_t>(mesh.triangles.size() - 1));
        int self_hits = 0, leaks = 0, steep_leaks = 0, convex_violations = 0;
        for (int i = 0; i < samples; ++i) {
            const std::uint32_t tri = pick(rng);
            const auto& t = mesh.triangles[tri];
            const double s = std::sqrt(u(rng)), b = u(rng);  // uniform on the triangle
            const Vec3 p = (1.0 - s) * mesh.vertices[t[0]] + (s * (1.0 - b)) * mesh.vertices[t[1]] +
                           (s * b) * mesh.vertices[t[2]];
            const Vec3& n = scene.Normal(0, tri);
            Vec3 d = UniformDirection(rng);
            if (Dot(d, n) < 0.0) d = -d;  // arriving from inside: d . n > 0
            const auto from_inside = sssval::mc::EvaluateFresnel(d, n, 1.4, 1.0);
            const Vec3 reflected = sssval::mc::ReflectDirection(d, n, from_inside.cos_i);
            auto inside_ray = [&](const Vec3& dir) {
                const SurfaceHit h = scene.Intersect(p, dir, kInfinity, Facing::kLeaving);
                if (!h.Found()) ++leaks;
                if (!h.Found() && std::fabs(Dot(dir, n)) > 1e-3) ++steep_leaks;
                if (h.Found() && h.triangle == tri) ++self_hits;
            };
            inside_ray(reflected);
            const SurfaceHit any = scene.Intersect(p, reflected, kInfinity, Facing::kAny, -n);
            if (any.Found() && any.triangle == tri) ++self_hits;
            if (from_inside.reflectance < 1.0) {  // refracted out
                const Vec3 out = sssval::mc::RefractDirection(d, n, from_inside);
                const SurfaceHit h = scene.Intersect(p, out, kInfinity, Facing::kEntering);
                if (h.Found() && h.triangle == tri) ++self_hits;
                if (kind == Shape::Kind::kSphere && h.Found()) ++convex_violations;
            }
            // Arriving from outside (-d . n > 0 towards the inside normal -n), refracted in.
            const Vec3 arriving = sssval::mc::ReflectDirection(d, n, Dot(d, n));  // d . n < 0
            const auto from_outside = sssval::mc::EvaluateFresnel(arriving, -n, 1.0, 1.4);
            inside_ray(sssval::mc::RefractDirection(arriving, -n, from_outside));
        }
        INFO((kind == Shape::Kind::kSphere ? "sphere" : "torus"));
        CHECK(self_hits == 0);
        CHECK(leaks <= 5);
        CHECK(steep_leaks == 0);
        CHECK(convex_violations == 0);
    }
}

TEST_CASE("the same hits at scales 1e-3 and 1e3", "[scene]") {
    // Float Embree with scale-relative slack and offsets: scaling the scene scales the answers.
    std::mt19937_64 rng(5);
    std::vector<Vec3> origins, directions;
    for (int i = 0; i < 2000; ++i) {
        origins.push_back(0.5 * UniformDirection(rng));
        directions.push_back(UniformDirection(rng));
    }
    std::vector<SurfaceHit> unit;
    for (const double scale : {1.0, 1e-3, 1e3}) {
        Transform t;
        t.scale = {scale, scale, scale};
        EmbreeScene scene;
        scene.AddMesh(Make(Shape::Kind::kTorus, 0, t));
        scene.Commit();
        int differ = 0;
        for (std::size_t i = 0; i < origins.size(); ++i) {
            const SurfaceHit h =
                scene.Intersect(scale * origins[i], directions[i], kInfinity, Facing::kLeaving);
            if (scale == 1.0) {
                unit.push_back(h);
                continue;
            }
            if (h.Found() != unit[i].Found() ||
                std::fabs(h.distance - scale * unit[i].distance) > 1e-9 * scale)
                ++differ;
        }
        CHECK(differ == 0);
    }
}

TEST_CASE("OffsetRayOrigin: integer ulps away from zero, absolute near zero", "[scene]") {
    const float p[3] = {1.0f, -2.0f, 1e-3f};
    float out[3];
    OffsetRayOrigin(p, {1.0, 1.0, 1.0}, 1.0, out);
    CHECK(out[0] == std::nextafter(1.0f, 2.0f) + 255 * (std::nextafter(1.0f, 2.0f) - 1.0f));
    CHECK(out[1] > -2.0f);  // moved along +n, i.e. towards zero for a negative coordinate
    CHECK(out[2] == static_cast<float>(1e-3 + 1.0 / 65536.0));
    OffsetRayOrigin(p, {}, 1.0, out);
    CHECK((out[0] == p[0] && out[1] == p[1] && out[2] == p[2]));
}
