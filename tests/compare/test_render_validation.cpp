// The render validation (compare/image/render_validation.h) and the render cache
// (compare/image/render_cache.h) end to end on a tiny scene: report rows with finite values, the
// cache hit of a second run (bitwise the same images, no MC render: its wall time is the first
// run's, read back), the cache key's sensitivity to the scene and the settings, and the metric
// definitions checked against an independent recomputation from the images.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/image/render_cache.h"
#include "compare/image/render_validation.h"
#include "render/exr_io.h"
#include "scene/scene_file.h"

using namespace sssval;
namespace fs = std::filesystem;

namespace {

struct TempDir {
    fs::path dir;
    explicit TempDir(const std::string& tag) {
        static int n = 0;
        dir = fs::temp_directory_path() /
              ("sssval-rv-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~TempDir() {
        std::error_code e;
        fs::remove_all(dir, e);
    }
};

scene::Scene Tiny(int size = 16) {
    scene::Scene s = scene::ReadScene("skin-sphere");
    s.camera.width = size;
    s.camera.height = size;
    s.source = scene::CanonicalSceneJson(s);
    return s;
}

RenderValidationOptions TinyOptions(const std::string& cache_dir) {
    RenderValidationOptions o;
    o.models = {"bd", "dipole"};
    o.mc_stop.spp = 8;
    o.diffusion.pixel_samples = 1;
    o.diffusion.subsurface.spacing_mfp = 1.0;
    o.diffusion.subsurface.irradiance_samples = 8;
    o.cache.cache_dir = cache_dir;
    return o;
}

bool SameLayers(const render::AovImage& a, const render::AovImage& b) {
    if (a.Layers().size() != b.Layers().size()) return false;
    for (const render::AovLayer& l : a.Layers()) {
        if (!b.HasLayer(l.name)) return false;
        const render::AovLayer& m = b.Layer(l.name);
        if (l.mean != m.mean || l.std_error != m.std_error) return false;  // bitwise
    }
    return true;
}

}  // namespace

TEST_CASE("render validation: rows, finite values, and the cache hit of a second run") {
    TempDir tmp("e2e");
    const scene::Scene scene = Tiny();
    const RenderValidationOptions o = TinyOptions((tmp.dir / "cache").string());
    const RenderValidation first = RunRenderValidation(scene, o);
    CHECK_FALSE(first.mc_cache_hit);
    REQUIRE(first.models.size() == 2);
    CHECK(first.mc_spp == 8);
    CHECK(first.mc_expected_relmse > 0.0);
    for (const ModelRenderValidation& m : first.models) {
        INFO(m.model);
        REQUIRE(m.error.empty());
        CHECK_FALSE(m.cache_hit);
        REQUIRE(m.pairs.size() == 4);
        CHECK(m.pairs[0].pair == "subsurface=sss+single");
        CHECK(m.pairs[1].pair == "multiple_front=sss_front");
        CHECK(m.pairs[2].pair == "multiple_back=sss_back");
        CHECK(m.pairs[3].pair == "single");
        for (const PairSummary& p : m.pairs) {
            CHECK(std::isfinite(p.relmse));
            CHECK(p.relmse >= 0.0);
            CHECK(std::isfinite(p.p95));
            REQUIRE(p.fraction_z_above_3);  // the MC has standard errors
            CHECK(*p.fraction_z_above_3 >= 0.0);
            CHECK(*p.fraction_z_above_3 <= 1.0);
            CHECK(p.edge_pixels > 0);
            CHECK(p.interior_pixels > 0);
        }
        REQUIRE(m.pairs[0].bias_percent);
        CHECK(std::isfinite(*m.pairs[0].bias_percent));
        CHECK(m.render_seconds > 0.0);
    }
    // Every mask pixel is either in the edge band or the interior.
    const render::AovLayer& mask = first.reference.Layer("mask");
    std::size_t in_mask = 0;
    for (std::size_t p = 0; p < first.reference.PixelCount(); ++p)
        in_mask +=
            mask.mean[3 * p] > 0.f || mask.mean[3 * p + 1] > 0.f || mask.mean[3 * p + 2] > 0.f;
    CHECK(first.models[0].pairs[0].edge_pixels + first.models[0].pairs[0].interior_pixels ==
          in_mask);

    const RenderValidation second = RunRenderValidation(scene, o);
    CHECK(second.mc_cache_hit);
    CHECK(second.mc_seconds == first.mc_seconds);  // read back, not re-rendered
    CHECK(SameLayers(first.reference, second.reference));
    for (std::size_t i = 0; i < 2; ++i) {
        CHECK(second.models[i].cache_hit);
        CHECK(SameLayers(*first.models[i].image, *second.models[i].image));
        CHECK(second.models[i].pairs[0].relmse == first.models[i].pairs[0].relmse);
    }
    // Without the cache the same seed renders bitwise the same MC image (the cache stores
    // 32-bit floats, which the renderer's image holds too).
    RenderCacheControl no_cache = o.cache;
    no_cache.use_cache = false;
    const CachedRender uncached =
        RunOrLoadMcRender(scene, render::RenderScene(scene), o.mc, o.mc_stop, no_cache);
    CHECK_FALSE(uncached.hit);
    CHECK(SameLayers(first.reference, uncached.image));

    // Outputs: report.md rows, report.json, strips.
    const fs::path out = tmp.dir / "out";
    WriteRenderValidation(out.string(), first, "test");
    for (const char* f :
         {"report.md", "report.json", "reference.exr", "bd/render.exr",
          "bd/strip_subsurface_vs_sss_single.png", "dipole/strip_multiple_back_vs_sss_back.png"})
        CHECK(fs::exists(out / f));
    std::ifstream in(out / "report.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    REQUIRE(j["models"].size() == 2);
    CHECK(j["models"][0]["pairs"][0]["relmse"].get<double>() == first.models[0].pairs[0].relmse);
    std::ifstream md_in(out / "report.md");
    const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
    CHECK(md.find("| bd | ") != std::string::npos);
    CHECK(md.find("| dipole | ") != std::string::npos);
    CHECK(md.find("## Speed against error") != std::string::npos);
}

TEST_CASE("render validation: relMSE and bias recomputed independently from the images") {
    TempDir tmp("metric");
    RenderValidationOptions o = TinyOptions((tmp.dir / "cache").string());
    o.models = {"bd"};
    const RenderValidation v = RunRenderValidation(Tiny(), o);
    const render::AovImage& r = v.reference;
    const render::AovImage& t = *v.models[0].image;
    double se = 0.0, sum_t = 0.0, sum_r = 0.0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < r.PixelCount(); ++p) {
        const float* m = &r.Layer("mask").mean[3 * p];
        if (!(m[0] > 0 || m[1] > 0 || m[2] > 0)) continue;
        for (int c = 0; c < 3; ++c) {
            const double ref = r.Layer("subsurface").mean[3 * p + c];
            const double test = static_cast<double>(t.Layer("sss").mean[3 * p + c]) +
                                t.Layer("single").mean[3 * p + c];
            se += (test - ref) * (test - ref) / (ref * ref + 1e-2);
            sum_t += test;
            sum_r += ref;
            ++n;
        }
    }
    REQUIRE(n > 0);
    // The image diff sums the test layers in float or double: agree to float rounding.
    CHECK(v.models[0].pairs[0].relmse == Approx(se / n).epsilon(1e-5));
    CHECK(*v.models[0].pairs[0].bias_percent ==
          Approx(100.0 * (sum_t - sum_r) / sum_r).margin(1e-3));
}

TEST_CASE("render cache key: changes with the scene and the settings, not with threads") {
    const scene::Scene a = Tiny(16);
    render::McRenderOptions o;
    render::McRenderStop stop;
    const std::string base = RenderCacheKeyText("mc", a, McRenderSettingsJson(o, stop));
    CHECK(RenderCacheKey(base).size() == 16);
    CHECK(base == RenderCacheKeyText("mc", Tiny(16), McRenderSettingsJson(o, stop)));
    render::McRenderOptions threads = o;
    threads.threads = 1;
    CHECK(base == RenderCacheKeyText("mc", a, McRenderSettingsJson(threads, stop)));

    CHECK(base != RenderCacheKeyText("mc", Tiny(17), McRenderSettingsJson(o, stop)));
    scene::Scene brighter = a;
    brighter.environment.radiance = {2.0, 2.0, 2.0};
    brighter.source = scene::CanonicalSceneJson(brighter);
    CHECK(base != RenderCacheKeyText("mc", brighter, McRenderSettingsJson(o, stop)));
    render::McRenderStop more = stop;
    more.spp = 32;
    CHECK(base != RenderCacheKeyText("mc", a, McRenderSettingsJson(o, more)));
    render::McRenderOptions seed = o;
    seed.seed = 2;
    CHECK(base != RenderCacheKeyText("mc", a, McRenderSettingsJson(seed, stop)));
    CHECK(RenderCacheKey(base) !=
          RenderCacheKey(RenderCacheKeyText("mc", a, McRenderSettingsJson(seed, stop))));
    // Each estimator option that changes the image changes the key.
    std::vector<render::McRenderOptions> others(5, o);
    others[0].area_lights_from_inside = true;
    others[1].area_lights_from_inside = false;
    others[2].straight_through_expected = false;
    others[3].chromatic_long_flights = 2.0;
    others[4].split_first_refraction = true;
    std::vector<std::string> keys{base};
    for (const render::McRenderOptions& other : others) {
        keys.push_back(RenderCacheKeyText("mc", a, McRenderSettingsJson(other, stop)));
        for (std::size_t k = 0; k + 1 < keys.size(); ++k) CHECK(keys[k] != keys.back());
    }

    render::DiffusionRenderOptions d;
    const std::string bd = RenderCacheKeyText("diffusion", a, DiffusionRenderSettingsJson("bd", d));
    CHECK(bd != RenderCacheKeyText("diffusion", a, DiffusionRenderSettingsJson("qd", d)));
    render::DiffusionRenderOptions eps = d;
    eps.max_solid_angle = 0.2;
    CHECK(bd != RenderCacheKeyText("diffusion", a, DiffusionRenderSettingsJson("bd", eps)));
    CHECK(bd != base);
}

TEST_CASE("render cache: a damaged entry is a miss and is replaced") {
    TempDir tmp("damaged");
    RenderCacheControl c;
    c.cache_dir = (tmp.dir / "cache").string();
    const scene::Scene s = Tiny(8);
    const render::RenderScene prepared(s);
    render::McRenderOptions o;
    render::McRenderStop stop;
    stop.spp = 2;
    const CachedRender first = RunOrLoadMcRender(s, prepared, o, stop, c);
    REQUIRE_FALSE(first.hit);
    REQUIRE(fs::exists(fs::path(first.dir) / "render.exr"));
    CHECK_FALSE(fs::exists(first.dir + ".partial"));  // the checkpoint is gone once published
    { std::ofstream(fs::path(first.dir) / "render.exr") << "not an EXR"; }
    const CachedRender again = RunOrLoadMcRender(s, prepared, o, stop, c);
    CHECK_FALSE(again.hit);
    CHECK(SameLayers(first.image, again.image));
    CHECK(RunOrLoadMcRender(s, prepared, o, stop, c).hit);
    render::McRenderStop timed = stop;
    timed.time_limit = 1.0;
    CHECK_THROWS_AS(RunOrLoadMcRender(s, prepared, o, timed, c), std::invalid_argument);
}

TEST_CASE("render cache: an interrupted MC render's checkpoint is resumed to the same image") {
    TempDir tmp("resume");
    RenderCacheControl c;
    c.cache_dir = (tmp.dir / "cache").string();
    const scene::Scene s = Tiny(8);
    const render::RenderScene prepared(s);
    render::McRenderOptions o;
    render::McRenderStop stop;
    stop.spp = 16;
    // An interrupted render leaves a checkpoint of its completed passes: make one of 4 spp
    // with the header the cache writes (RunMcRender's checkpoint format).
    const std::string key = RenderCacheKeyText("mc", s, McRenderSettingsJson(o, stop));
    const fs::path partial = fs::path(c.cache_dir) / "render" / (RenderCacheKey(key) + ".partial");
    fs::create_directories(partial);
    render::McRenderSums sums(8, 8);
    REQUIRE(render::RenderMcPass(prepared, o, 4, sums));
    nlohmann::json header;
    header["scene"] = s.name;
    header["scene_source"] = s.source;
    header["seed"] = o.seed;
    header["cache_key"] = key;
    render::WriteMcRenderCheckpoint((partial / "checkpoint.bin").string(), header, sums, 1.5);
    const CachedRender resumed = RunOrLoadMcRender(s, prepared, o, stop, c);
    CHECK(resumed.resumed);
    CHECK(resumed.meta["spp"] == 16);
    CHECK(resumed.wall_seconds >= 1.5);  // the interrupted part's time is counted
    RenderCacheControl none = c;
    none.use_cache = false;
    const CachedRender straight = RunOrLoadMcRender(s, prepared, o, stop, none);
    CHECK(SameLayers(resumed.image, straight.image));
}

TEST_CASE("render validation: bad input") {
    TempDir tmp("bad");
    RenderValidationOptions o = TinyOptions((tmp.dir / "cache").string());
    o.models = {"nosuch"};
    CHECK_THROWS_WITH(RunRenderValidation(Tiny(), o), Catch::Contains("models 'nosuch'"));
    o.models = {"ss"};  // single scattering alone is not a renderable model
    CHECK_THROWS_AS(RunRenderValidation(Tiny(), o), std::invalid_argument);
    CHECK_FALSE(fs::exists(tmp.dir / "cache"));  // nothing rendered
}

TEST_CASE("render validation: a scene whose object is out of view has no metric to pass") {
    TempDir tmp("out-of-view");
    scene::Scene s = Tiny(8);
    s.camera.look_at = s.camera.position + (s.camera.position - s.camera.look_at);  // away
    s.source = scene::CanonicalSceneJson(s);
    RenderValidationOptions o = TinyOptions((tmp.dir / "cache").string());
    o.models = {"bd"};
    o.mc_stop.spp = 1;
    CHECK_THROWS_WITH(
        RunRenderValidation(s, o),
        Catch::Contains("no translucent object is in view") && Catch::Contains("0 pixels"));
}
