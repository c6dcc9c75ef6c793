// Reading what we did not write costs time linear in its size (issue 14, point 2: 10^5 layers
// once took seconds before one photon ran, and grew faster than linearly). BM_McConfigFile/N
// times what `sssval mc --config` does with an N-layer file before its first photon: parse
// with line locations (core/json_locate.h), read (mc/run/config.h), validate, and echo it into
// the outputs' provenance. Google Benchmark fits the complexity over N = 10^3 .. 10^5
// (BigO/RMS rows): the fit must be O(N), with a small RMS.
//
// Run: build-dir/bench/bench_readers --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <sstream>
#include <string>

#include "mc/run/config.h"

using namespace sssval;

namespace {

std::string LayersFile(int layers) {
    std::ostringstream text;
    text << R"({"photons": 1, "layers": [)";
    for (int i = 0; i < layers; ++i)
        text << (i > 0 ? ", " : "")
             << R"({"mua": 0.1, "mus": 1, "g": 0.5, "n": 1.4, "thickness": 0.01})";
    text << "]}";
    return text.str();
}

// The parse alone (nlohmann::json and the line locator): the part that grew fastest.
void BM_Parse(benchmark::State& state) {
    const std::string text = LayersFile(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        const JsonDocument doc =
            JsonDocument::Parse(text, "layers.json", kMcConfigFileLimits.max_depth);
        benchmark::DoNotOptimize(&doc);
    }
    state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Parse)
    ->RangeMultiplier(10)
    ->Range(1000, 100000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
void BM_McConfigFile(benchmark::State& state) {
    const std::string text = LayersFile(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        const JsonDocument doc =
            JsonDocument::Parse(text, "layers.json", kMcConfigFileLimits.max_depth);
        McConfig config;
        ReadMcConfig(doc, JsonPointer(""), config);
        ValidateMcConfig(config);
        benchmark::DoNotOptimize(McConfigToJson(config).dump());
    }
    state.SetComplexityN(state.range(0));
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_McConfigFile)
    ->RangeMultiplier(10)
    ->Range(1000, 100000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

}  // namespace

BENCHMARK_MAIN();
