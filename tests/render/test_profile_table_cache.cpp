// Profile tables shared within a process (render/profile_table_cache.h): one build per key,
// also under concurrent requests; a failed build is not cached; a second object of the same
// material reuses its tables and gives bitwise the same exitance.
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "diffusion_scenes.h"
#include "render/profile_table_cache.h"
#include "render/subsurface_exitance.h"

namespace sssval::render {
namespace {

std::unique_ptr<ProfileSet> ExponentialSet(double scale) {
    std::vector<ProfileSet::Function> f = {[scale](double r) { return std::exp(-r / scale); }};
    return std::make_unique<ProfileSet>(std::move(f), 1e-3, 10.0, ProfileEval::kTable);
}

}  // namespace

TEST_CASE("profile table cache: one build per key, the same set afterwards", "[profilecache]") {
    int builds = 0;
    auto build = [&] {
        ++builds;
        return ExponentialSet(1.0);
    };
    const auto a = CachedProfileSet("test exp 1", build);
    const auto b = CachedProfileSet("test exp 1", build);
    CHECK(builds == 1);
    CHECK(a.get() == b.get());
    const auto c = CachedProfileSet("test exp 2", [&] {
        ++builds;
        return ExponentialSet(2.0);
    });
    CHECK(builds == 2);
    CHECK(c.get() != a.get());
    double va = 0.0, vc = 0.0;
    a->Evaluate(1.0, &va);
    c->Evaluate(1.0, &vc);
    CHECK(va == Approx(std::exp(-1.0)).epsilon(1e-6));
    CHECK(vc == Approx(std::exp(-0.5)).epsilon(1e-6));
    CHECK(ProfileKeyNumber(0.1) == "0x1.999999999999ap-4");  // every bit of the double
}

TEST_CASE("profile table cache: concurrent requests build once; a failure is not cached",
          "[profilecache]") {
    std::atomic<int> builds{0};
    std::vector<std::shared_ptr<const ProfileSet>> got(8);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < got.size(); ++t)
        threads.emplace_back([&, t] {
            got[t] = CachedProfileSet("test concurrent", [&] {
                builds.fetch_add(1);
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
                return ExponentialSet(3.0);
            });
        });
    for (std::thread& t : threads) t.join();
    CHECK(builds.load() == 1);
    for (const auto& s : got) CHECK(s.get() == got[0].get());

    int attempts = 0;
    auto failing = [&]() -> std::unique_ptr<ProfileSet> {
        ++attempts;
        throw std::invalid_argument("profile table: test failure");
    };
    CHECK_THROWS_WITH(CachedProfileSet("test failing", failing), "profile table: test failure");
    CHECK_THROWS_WITH(CachedProfileSet("test failing", failing), "profile table: test failure");
    CHECK(attempts == 2);
}

TEST_CASE("profile table cache: a second object of the same material reuses the tables",
          "[profilecache]") {
    const scene::Scene s = test::FlatBoxScene({6.0, 2.0, 6.0}, 0.1, 0.9, 1.3);
    const RenderScene scene(s);
    const SwissMaterial m = PhysicalMaterial(*s.objects[0].translucent, "bd");
    SubsurfaceOptions o;
    o.spacing_mfp = 0.5;
    o.threads = 1;
    const SubsurfaceExitance first(scene, 0, m, o);
    const std::size_t built = ProfileSetsBuilt();
    const SubsurfaceExitance second(scene, 0, m, o);
    CHECK(ProfileSetsBuilt() == built);  // the R and single-scattering sets: both cached
    SwissMaterial other = m;
    other.layers[kTop].model = "dipole";
    const SubsurfaceExitance third(scene, 0, other, o);
    CHECK(ProfileSetsBuilt() == built + 1);  // a new R set; single scattering shared
    const Exitance a = first.At({0.3, 1.0, -0.2}, 0.05), b = second.At({0.3, 1.0, -0.2}, 0.05);
    for (int c = 0; c < 3; ++c) {
        CHECK(a.front[kTop][c] > 0.0);
        CHECK(a.front[kTop][c] == b.front[kTop][c]);
        CHECK(a.single_front[c] == b.single_front[c]);
    }
}

}  // namespace sssval::render
