// Transport in a triangle mesh against the plane-parallel kernel (issue 8 goal: >= 30 % of its
// volumetric steps per second per core): the rendering medium (albedo 0.99, g = 0, eta = 1.3,
// mu_t = 1 / mm, Rd(r) in 2000 bins of 0.01 mm), a pencil beam at normal incidence, one thread,
//   - BM_PlaneParallel: the semi-infinite layer geometry (mc/layer_geometry.h);
//   - BM_MeshSphere/R: a sphere of radius R mm (R mfp) of 9,680 triangles (the default
//     icosphere), MeshGeometry (scene/mesh_geometry.h), the beam entering at its top;
//   - BM_MeshSphereClearanceOnly/R: the same without the bounding balls
//     (scene/bounding_ball_grid.h), the clearance grid alone skipping queries.
//   - BM_AnalyticSphere/R: the same sphere as the exact ray-sphere intersection, a step that
//     ends inside answered by one product-sum as the layers' (no grids, no memory): what the
//     kernel's own costs in a sphere (more surface hits per collision, fewer collisions per
//     photon) leave of the plane's speed, the ceiling of any geometry of that shape.
//   - BM_MeshSphereExactQueries/R: the mesh's shortcuts, every step they leave answered by the
//     exact sphere instead of Embree: the mesh kernel if its queries cost nothing (its photons
//     walk the analytic sphere's; docs/guide/speed.md).
// The mesh cases also report queries_per_step: the Embree ray queries per collision step,
// counted by the scene (EmbreeScene::QueriesOnThisThread) on an untimed pass over the first
// 2,000 photons through the kernel's own path (its carried bound; the entry memo answers every
// entry query but the first).
// Both run the same kernel loop (mc/transport.h's TracePhoton, weighted, Fresnel split).
//
// Run: build-dir/bench/bench_scene --benchmark_repetitions=3
// --benchmark_report_aggregates_only=true Counters: steps_per_cpu_s = collisions per second of
// process CPU time (one core, robust on a shared machine); photons_per_cpu_s likewise.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bench/bench_cases.h"
#include "mc/layer_geometry.h"
#include "mc/photon_record.h"
#include "mc/simulation.h"
#include "mc/transport.h"
#include "scene/bounding_ball_grid.h"
#include "scene/mesh_geometry.h"
#include "scene/procedural.h"

using namespace sssval;
using namespace sssval::mc;

namespace {

using bench::ProcessCpuSeconds;
using bench::RenderingCase;

template <class G>
void Run(benchmark::State& state, const G& geometry, const SimulationConfig& config,
         std::uint64_t photons) {
    const PreparedSource source(config.source);
    const TallyLayout layout = LayoutFor(config.tallies, geometry.Regions());
    const TransportControls controls{config.roulette.threshold, config.roulette.survival,
                                     config.max_steps};
    double cpu_seconds = 0.0;
    std::uint64_t events = 0, traced = 0;
    for (auto _ : state) {
        PhotonRecord record(layout, config.tallies);
        Tally tally(layout);
        const double start = ProcessCpuSeconds();
        for (std::uint64_t photon = 0; photon < photons; ++photon) {
            PhotonRng source_rng(config.seed, photon, kSourceStreamBlock);
            const Entry entry = SampleSourceEntry(source, source_rng);
            EventRng rng(config.seed, photon);
            record.Finish(tally, TracePhoton<true, true>(geometry, controls, entry, rng, record));
        }
        cpu_seconds += ProcessCpuSeconds() - start;
        events += tally.events();
        traced += photons;
        benchmark::DoNotOptimize(tally);
    }
    state.counters["steps_per_cpu_s"] = static_cast<double>(events) / cpu_seconds;
    state.counters["photons_per_cpu_s"] = static_cast<double>(traced) / cpu_seconds;
    state.counters["steps_per_photon"] = static_cast<double>(events) / static_cast<double>(traced);
}

// The Embree queries per collision step of the kernel's own walk (its carried bound, shortcuts
// and entry memo), over the first 2,000 photons: the scene's count of the queries it made.
double QueriesPerStep(const scene::MeshGeometry& mesh, const SimulationConfig& config) {
    const PreparedSource source(config.source);
    const TallyLayout layout = LayoutFor(config.tallies, mesh.Regions());
    const TransportControls controls{config.roulette.threshold, config.roulette.survival,
                                     config.max_steps};
    PhotonRecord record(layout, config.tallies);
    Tally tally(layout);
    const std::uint64_t before = scene::EmbreeScene::QueriesOnThisThread();
    for (std::uint64_t photon = 0; photon < 2000; ++photon) {
        PhotonRng source_rng(config.seed, photon, kSourceStreamBlock);
        const Entry entry = SampleSourceEntry(source, source_rng);
        EventRng rng(config.seed, photon);
        record.Finish(tally, TracePhoton<true, true>(mesh, controls, entry, rng, record));
    }
    const std::uint64_t queries = scene::EmbreeScene::QueriesOnThisThread() - before;
    return static_cast<double>(queries) / static_cast<double>(tally.events());
}

void BM_PlaneParallel(benchmark::State& state) {
    const SimulationConfig config = RenderingCase();
    const LayerGeometry geometry(config.stack);
    Run(state, geometry, config, 20'000);
}

// The sphere of radius R mm of the mesh cases, its top at the origin, up = -z.
scene::MeshGeometry SphereMesh(double radius, scene::QueryShortcuts shortcuts) {
    scene::Shape sphere;
    sphere.kind = scene::Shape::Kind::kSphere;
    sphere.radius = radius;
    scene::Transform place;
    place.translate = {0.0, 0.0, radius};  // the top of the sphere at the origin, up = -z
    Medium medium;
    medium.sigma_a = 0.01;
    medium.sigma_s = 0.99;
    medium.n = 1.3;
    return scene::MeshGeometry(scene::BuildShape(sphere, place), medium, {0.0, 0.0, -1.0}, 1.0,
                               shortcuts);
}

void MeshSphere(benchmark::State& state, scene::QueryShortcuts shortcuts) {
    const SimulationConfig config = RenderingCase();
    const scene::MeshGeometry geometry = SphereMesh(static_cast<double>(state.range(0)), shortcuts);
    // The safe balls are built on the first step that needs them: build them before the clock.
    if (shortcuts == scene::QueryShortcuts::kClearanceAndBalls)
        benchmark::DoNotOptimize(geometry.Balls());
    Run(state, geometry, config, 20'000);
    state.counters["queries_per_step"] = QueriesPerStep(geometry, config);
}

// A sphere of radius R centred at (0, 0, R), exactly: |o + t d - c| = R, the far root from inside,
// the near one from outside (b = d.(o - c), t = -b -+ sqrt(b^2 - |o - c|^2 + R^2)); up = -z as
// the mesh cases. A benchmark's reference geometry only: the mesh is its polyhedral image.
struct AnalyticSphere {
    double radius;
    Vec3 centre;
    KernelMedium medium;
    Interface Hit(const Vec3& o, const Vec3& d, int region, double within) const {
        const Vec3 oc = o - centre;
        const double b = Dot(d, oc);
        const double disc = b * b - (Dot(oc, oc) - radius * radius);
        if (region < 0) {
            if (!(disc > 0.0) || b > 0.0) return {kInfinity, {0.0, 0.0, 1.0}, 1.0, 1.0, region};
            const double t = std::max(-b - std::sqrt(disc), 0.0);
            const Vec3 n = (1.0 / radius) * (o + t * d - centre);
            return {t, -n, 1.0, medium.n, 0};
        }
        const double t = -b + std::sqrt(std::max(disc, 0.0));
        if (!(t <= within)) return {kInfinity, {0.0, 0.0, 1.0}, medium.n, medium.n, region};
        const Vec3 n = (1.0 / radius) * (o + t * d - centre);
        return {t, n, medium.n, 1.0, n.z <= 0.0 ? kOutsideTop : kOutsideBottom};
    }
    Interface NextInterface(const Vec3& o, const Vec3& d, int region) const {
        return Hit(o, d, region, kInfinity);
    }
    Interface NextInterfaceWithin(const Vec3& o, const Vec3& d, int region, double l) const {
        // A convex body holds the segment when it holds the end: one product-sum, as the
        // layers' test of the end's z (the borderline roundings aside, the exact root's answer).
        const Vec3 q = o + l * d - centre;
        if (region >= 0 && Dot(q, q) < radius * radius)
            return {kInfinity, {0.0, 0.0, 1.0}, medium.n, medium.n, region};
        return Hit(o, d, region, l);
    }
    const KernelMedium& MediumOf(int /*region*/) const { return medium; }
    int Regions() const { return 1; }
};

// The mesh's shortcuts, in the kernel's order (MeshGeometry's stateful NextInterfaceWithin), with
// every step they leave answered by the exact sphere instead of an Embree query: a few dozen
// instructions for the query's 1,200 or so. What the mesh kernel would run at if its queries cost
// (nearly) nothing: the bound of any faster way to answer them (a face list, packets). Not a
// geometry for results: the mesh is the sphere's inscribed polyhedron, so a segment the
// shortcuts clear of faces stays inside the sphere too, and the photons walk the analytic
// sphere's (the same collisions), the shortcuts' cost added to each step. The shortcuts are
// MeshGeometry's own (StepIsClear, as its stateful NextInterfaceWithin runs them).
struct MeshShortcutsExactQueries {
    const scene::MeshGeometry& mesh;
    AnalyticSphere sphere;
    using PhotonState = scene::MeshGeometry::PhotonState;

    Interface None(int region) const {
        return {kInfinity, {0.0, 0.0, 1.0}, sphere.medium.n, sphere.medium.n, region};
    }
    Interface NextInterface(const Vec3& o, const Vec3& d, int region) const {
        return sphere.NextInterface(o, d, region);
    }
    Interface NextInterfaceWithin(const Vec3& o, const Vec3& d, int region, double l) const {
        if (region >= 0 && mesh.SkipsQuery(o, d, l)) return None(region);
        return sphere.Hit(o, d, region, l);
    }
    Interface NextInterfaceWithin(const Vec3& o, const Vec3& d, int region, double l,
                                  PhotonState& state) const {
        if (region < 0) {
            state.clear = 0.0;
            return sphere.Hit(o, d, region, l);
        }
        if (mesh.StepIsClear(o, d, l, state)) return None(region);
        const Interface hit = sphere.Hit(o, d, region, l);
        if (hit.distance != kInfinity) state.clear = 0.0;
        return hit;
    }
    const KernelMedium& MediumOf(int /*region*/) const { return sphere.medium; }
    int Regions() const { return 1; }
};

void BM_AnalyticSphere(benchmark::State& state) {
    const SimulationConfig config = RenderingCase();
    const double radius = static_cast<double>(state.range(0));
    const AnalyticSphere sphere{radius, {0.0, 0.0, radius}, KernelMedium(config.stack.layers[0])};
    Run(state, sphere, config, 20'000);
}

void BM_MeshSphereExactQueries(benchmark::State& state) {
    const SimulationConfig config = RenderingCase();
    const double radius = static_cast<double>(state.range(0));
    const scene::MeshGeometry mesh = SphereMesh(radius, scene::QueryShortcuts::kClearanceAndBalls);
    benchmark::DoNotOptimize(mesh.Balls());
    const MeshShortcutsExactQueries hybrid{
        mesh, {radius, {0.0, 0.0, radius}, KernelMedium(config.stack.layers[0])}};
    Run(state, hybrid, config, 20'000);
}

void BM_MeshSphere(benchmark::State& state) {
    MeshSphere(state, scene::QueryShortcuts::kClearanceAndBalls);
}

void BM_MeshSphereClearanceOnly(benchmark::State& state) {
    MeshSphere(state, scene::QueryShortcuts::kClearance);
}

// The safe balls' build (scene/bounding_ball_grid.h) for the sphere of radius R on W workers
// (BM_BallGridBuild/R/W): the fixed cost a mesh render or mesh run pays before its first photon.
void BM_BallGridBuild(benchmark::State& state) {
    scene::Shape sphere;
    sphere.kind = scene::Shape::Kind::kSphere;
    sphere.radius = static_cast<double>(state.range(0));
    const scene::TriangleMesh mesh = scene::BuildShape(sphere, scene::Transform{});
    for (auto _ : state) {
        const scene::BoundingBallGrid balls(mesh, static_cast<unsigned>(state.range(1)));
        benchmark::DoNotOptimize(balls.Reach());
    }
}

}  // namespace

BENCHMARK(BM_PlaneParallel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeshSphere)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeshSphereClearanceOnly)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyticSphere)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeshSphereExactQueries)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BallGridBuild)
    ->Args({20, 1})
    ->Args({20, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
