// The results versions (core/results_version.h) held to what they version: fingerprints of
// `sssval mc` runs and of renders by both methods, recorded with the version numbers in
// data/results_fingerprints.json (docs/design.md#file-contracts, "Results versions").
//
// This is not a test of correctness (every other test is); it guards the caches. They key on
// the versions, so a change of any result that keeps the numbers would let a cache hand out
// results the program no longer computes. When this test fails, the results changed: if that
// was meant, bump the version it names and record the new fingerprints with
//   SSSVAL_RECORD_FINGERPRINTS=1 build/tests/tests_cli "[results_version]"
// (recording refuses a changed fingerprint under an unchanged version).
//
// A fingerprint hashes every number of the outputs to 9 significant digits, not their bits:
// a change of the code changes Monte Carlo results at the level of their noise (1e-3 here),
// far above that, while a last-bit difference of libm between machines or between the
// optimised and the sanitizer build (which runs this test too) stays below it. A number whose
// 1-ulp difference crosses a rounding boundary of the 9th digit would differ: about 1e-7 of
// the ~10^4 numbers hashed, so a false failure about once in 10^3 machines that differ at all.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/fnv1a.h"
#include "core/results_version.h"
#include "render/exr_io.h"
#include "tests/cli/cli_run.h"

namespace {

namespace fs = std::filesystem;
using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;

std::string Digits9(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

/// Every field of a CSV text, numbers to 9 significant digits, provenance lines (# ...) left out.
std::string CanonicalCsv(const std::string& text) {
    std::istringstream lines(text);
    std::string line, out;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::string field;
        while (std::getline(fields, field, ',')) {
            char* end = nullptr;
            const double value = std::strtod(field.c_str(), &end);
            out += (!field.empty() && *end == '\0') ? Digits9(value) : field;
            out += ',';
        }
        out += '\n';
    }
    return out;
}

/// Every CSV of an `sssval mc` output directory, in name order.
std::string McFingerprint(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".csv") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    REQUIRE(!files.empty());
    std::string text;
    for (const auto& file : files)
        text += file.filename().string() + "\n" + CanonicalCsv(ReadWhole(file));
    return sssval::Fnv1a64Hex(text);
}

/// Every pixel of every layer (means and standard errors) of a render's render.exr.
std::string RenderFingerprint(const fs::path& exr) {
    const sssval::render::ExrFile file = sssval::render::ReadExr(exr.string());
    std::string text;
    for (const auto& layer : file.image.Layers()) {
        text += layer.name + "\n";
        for (const auto* values : {&layer.mean, &layer.std_error})
            for (float v : *values) text += Digits9(v) + ",";
        text += "\n";
    }
    return sssval::Fnv1a64Hex(text);
}

// Each MC case exercises other parts of the kernel: layers with index steps, g, a slab's
// transmission and every optional tally; an oblique beam on a half-space with the angle and
// x-y maps; the mesh geometry (Embree) of a sphere.
const std::map<std::string, std::string> kMcCases = {
    {"mc layered slab",
     R"({"layers": [{"mua": 0.2, "mus": 2.0, "g": 0.8, "n": 1.4, "thickness": 0.3},
                    {"mua": 0.05, "mus": 1.0, "g": 0.0, "n": 1.33, "thickness": 2}],
         "n_above": 1.0, "n_below": 1.2,
         "tallies": {"r_max": 4, "bins": 20, "angle_bins": 6, "z_bins": 10, "dz": 0.25,
                     "path_bins": 8, "path_max": 20},
         "photons": 20000, "seed": 7})"},
    {"mc oblique half-space",
     R"({"layers": [{"mua": 0.01, "mus": 1.0, "g": 0.5, "n": 1.3}],
         "source": {"type": "pencil", "incidence_angle_deg": 60},
         "tallies": {"r_max": 5, "bins": 10, "xy_bins": 8, "xy_half_width": 4},
         "photons": 20000, "seed": 8})"},
    {"mc mesh sphere",
     R"({"layers": [{"mua": 0.05, "mus": 2.0, "g": 0.3, "n": 1.4}],
         "geometry": {"shape": {"type": "sphere", "radius": 3}, "entry": [0, 3, 0],
                      "direction": [0, -1, 0]},
         "tallies": {"r_max": 5, "bins": 10}, "photons": 10000, "seed": 9})"},
};

// The built-in scenes by each method, small: every material kind (translucent, Lambert, the
// three-layer S(wi)SS), every light kind (environment, quad, sphere, directional, spot), a slab
// thickness, a PLY mesh with its holes closed; and the directional dipole, the one layer model
// evaluated with the light's direction.
const std::vector<std::string> kMcScenes = {"skin-sphere",  "backlit-disc", "marble-cube",
                                            "swiss-sphere", "skin-sun45",   "skin-spot",
                                            "holey-sphere"};
const std::vector<std::pair<std::string, std::string>> kDiffusionScenes = {
    {"skin-sphere", ""}, {"backlit-disc", ""}, {"swiss-sphere", ""},
    {"skin-sun45", ""},  {"skin-spot", ""},    {"skin-sun45", "dirpole"}};

struct Fingerprints {
    std::map<std::string, std::string> mc, render;
};

Fingerprints Compute(const ScratchDir& scratch) {
    Fingerprints f;
    int n = 0;
    for (const auto& [name, config] : kMcCases) {
        const std::string tag = "mc" + std::to_string(n++);
        sssval::WriteFileAtomically(scratch / (tag + ".json"), config);
        const auto run = RunSssval(
            scratch, {"mc", "--config", tag + ".json", "--out", tag, "--threads", "2", "--quiet"});
        INFO(name << ": " << run.err);
        REQUIRE(run.status == 0);
        f.mc[name] = McFingerprint(scratch.dir / tag);
    }
    const auto render = [&](const std::string& scene, const std::string& method,
                            const std::string& model) {
        const std::string out = method + "-" + scene + (model.empty() ? "" : "-" + model);
        std::vector<std::string> args = {"render",    scene,      "--method", method,  "--width",
                                         "8",         "--height", "8",        "--out", out,
                                         "--threads", "2",        "--quiet"};
        if (method == "mc") args.insert(args.end(), {"--spp", "2"});
        if (!model.empty()) args.insert(args.end(), {"--model", model});
        const auto run = RunSssval(scratch, args);
        INFO(method << " " << scene << ": " << run.err);
        REQUIRE(run.status == 0);
        f.render["render " + method + " " + scene + (model.empty() ? "" : " --model " + model)] =
            RenderFingerprint(scratch.dir / out / "render.exr");
    };
    for (const auto& scene : kMcScenes) render(scene, "mc", "");
    for (const auto& [scene, model] : kDiffusionScenes) render(scene, "diffusion", model);
    return f;
}

const fs::path kRecordFile = fs::path(SSSVAL_SOURCE_DIR) / "data" / "results_fingerprints.json";

nlohmann::ordered_json Versions(bool render) {
    nlohmann::ordered_json v;
    v["mc_results_version"] = sssval::kMcResultsVersion;
    if (render) v["render_results_version"] = sssval::kRenderResultsVersion;
    return v;
}

nlohmann::ordered_json Family(bool render, const std::map<std::string, std::string>& cases) {
    nlohmann::ordered_json j;
    j["versions"] = Versions(render);
    j["cases"] = cases;
    return j;
}

}  // namespace

TEST_CASE("the results versions change whenever the results do", "[cli][results_version]") {
    ScratchDir scratch("results-version");
    const Fingerprints now = Compute(scratch);
    // The same runs at 1 thread are the same numbers (the fingerprints are of results, not of
    // a schedule): otherwise a recorded fingerprint would depend on the machine's cores.
    const std::string one_thread = [&] {
        sssval::WriteFileAtomically(scratch / "again.json", kMcCases.at("mc layered slab"));
        REQUIRE(RunSssval(scratch, {"mc", "--config", "again.json", "--out", "again", "--threads",
                                    "1", "--quiet"})
                    .status == 0);
        return McFingerprint(scratch.dir / "again");
    }();
    CHECK(one_thread == now.mc.at("mc layered slab"));

    const nlohmann::ordered_json recorded =
        fs::exists(kRecordFile) ? nlohmann::ordered_json::parse(ReadWhole(kRecordFile))
                                : nlohmann::ordered_json::object();
    const bool record = std::getenv("SSSVAL_RECORD_FINGERPRINTS") != nullptr;
    bool refused = false;
    for (const bool render : {false, true}) {
        const char* family = render ? "render" : "mc";
        const auto& cases = render ? now.render : now.mc;
        const nlohmann::ordered_json old = recorded.value(family, nlohmann::ordered_json());
        const bool same_versions = !old.is_null() && old["versions"] == Versions(render);
        INFO("recorded " << family << " versions "
                         << (old.is_null() ? "none" : old["versions"].dump()) << ", now "
                         << Versions(render).dump());
        if (!record) CHECK(same_versions);
        if (!record) CHECK((!old.is_null() && old["cases"].size() == cases.size()));
        for (const auto& [name, fingerprint] : cases) {
            const std::string was = old.is_null() ? "" : old["cases"].value(name, "");
            INFO(name << ": fingerprint " << fingerprint << ", recorded '" << was << "'. The "
                      << family << " results changed: bump "
                      << (render ? "kRenderResultsVersion (or kMcResultsVersion)"
                                 : "kMcResultsVersion")
                      << " in core/results_version.h and record (see this file's comment)");
            // Recording takes a new fingerprint only under new version numbers.
            if (record && !same_versions) continue;
            CHECK(was == fingerprint);
            refused = refused || was != fingerprint;
        }
    }
    if (record && !refused) {
        nlohmann::ordered_json out;
        out["_about"] =
            "Fingerprints of results under the results versions of core/results_version.h; "
            "written by tests/cli/test_results_version.cpp (see its comment), never by hand.";
        out["mc"] = Family(false, now.mc);
        out["render"] = Family(true, now.render);
        sssval::WriteFileAtomically(kRecordFile.string(), out.dump(2) + "\n");
    }
}
