// The MC renderer's checkpoint file: a bitwise round trip, and one clear "PATH: ..." refusal for
// an altered, truncated, foreign or older file, one whose header claims an image its sums
// do not hold (checked before anything of that size is allocated), or one whose header and
// sums disagree with each other.
#include <catch2/catch.hpp>
#include <functional>
#include <string>
#include <vector>

#include "core/results_version.h"
#include "core/sha256.h"
#include "render/mc_render_run.h"
#include "tests/render/render_test_files.h"

using Catch::Contains;
using namespace sssval::render;
using namespace sssval::render::test;

namespace {

McRenderSums SmallSums() {
    McRenderSums sums(3, 2);
    for (std::size_t i = 0; i < sums.sum.size(); ++i) {
        sums.sum[i] = 0.1 * static_cast<double>(i) + 1e-300;
        sums.sum2[i] = sums.sum[i] * sums.sum[i];
        sums.odd_sum[i] = 0.375 * sums.sum[i];  // the odd samples' share: <= the full sums
        sums.odd_sum2[i] = 0.25 * sums.sum2[i];
    }
    // Normals of any sign; a mask sum in [0, samples] and a depth sum >= 0 per pixel.
    for (std::size_t i = 0; i < sums.geometry.size(); ++i)
        sums.geometry[i] = i % 5 == 0   ? static_cast<double>(i / 5)
                           : i % 5 == 4 ? 0.25 * i
                                        : -0.5 * i;
    sums.samples = 7;
    sums.paths = 7 * 6;  // a path per sample and pixel (all channels)
    sums.rays = 13;
    sums.steps = 17;
    sums.lost_paths = 1;
    return sums;
}

// The checkpoint's bytes with `from` replaced by `to` (of the same length, so the header's size
// prefix stays right) and the digest recomputed: a well-formed file another build could write.
std::string Rewritten(std::string bytes, const std::string& from, const std::string& to) {
    constexpr std::size_t kDigestChars = 64;  // SHA-256 in hex, the file's last bytes
    const std::size_t at = bytes.find(from);
    REQUIRE(at != std::string::npos);
    REQUIRE(from.size() == to.size());
    bytes.replace(at, from.size(), to);
    const std::string body = bytes.substr(0, bytes.size() - kDigestChars);
    return body + sssval::Sha256Hex(body);
}

std::string Refusal(const std::string& path) {
    try {
        (void)ReadMcRenderCheckpoint(path);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "accepted";
}

}  // namespace

TEST_CASE("A render checkpoint reads back bitwise", "[checkpoint]") {
    const auto dir = Scratch("checkpoint");
    const std::string path = (dir / "checkpoint.bin").string();
    const McRenderSums sums = SmallSums();
    WriteMcRenderCheckpoint(path, {{"scene", "test"}, {"seed", 3}}, sums, 2.5);
    const McRenderCheckpoint back = ReadMcRenderCheckpoint(path);
    CHECK(back.sums.width == 3);
    CHECK(back.sums.height == 2);
    CHECK(back.sums.sum == sums.sum);
    CHECK(back.sums.sum2 == sums.sum2);
    CHECK(back.sums.odd_sum == sums.odd_sum);
    CHECK(back.sums.odd_sum2 == sums.odd_sum2);
    CHECK(back.sums.geometry == sums.geometry);
    CHECK(back.sums.samples == 7);
    CHECK(back.sums.lost_paths == 1);
    CHECK(back.wall_seconds == 2.5);
    CHECK(back.header.at("scene") == "test");
}

TEST_CASE("An altered, truncated, foreign or older render checkpoint is refused", "[checkpoint]") {
    const auto dir = Scratch("checkpoint_bad");
    const std::string good = (dir / "good.bin").string();
    WriteMcRenderCheckpoint(good, {{"seed", 3}}, SmallSums(), 1.0);
    const std::string bytes = ReadBytes(good);
    const std::string path = (dir / "bad.bin").string();

    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x01;
    WriteBytes(path, flipped);
    CHECK_THAT(Refusal(path), Contains(path) && Contains("digest mismatch"));

    WriteBytes(path, bytes.substr(0, bytes.size() - 100));
    CHECK_THAT(Refusal(path), Contains("digest mismatch"));

    WriteBytes(path, "{\"not\": \"a checkpoint\"}");
    CHECK_THAT(Refusal(path), Contains("not an sssval render checkpoint"));

    std::string format1 = bytes;
    format1[7] = '1';
    WriteBytes(path, format1);
    CHECK_THAT(Refusal(path), Contains("older sssval"));

    std::string format2 = bytes;  // before the half images
    format2[7] = '2';
    WriteBytes(path, format2);
    CHECK_THAT(Refusal(path), Contains("older sssval (format 2"));

    std::string format3 = bytes;  // a path per channel, before multiple_front and multiple_back
    format3[7] = '3';
    WriteBytes(path, format3);
    CHECK_THAT(Refusal(path), Contains("older sssval (format 3"));

    std::string format4 = bytes;  // a path per channel or no multiple_front and multiple_back
    format4[7] = '4';
    WriteBytes(path, format4);
    CHECK_THAT(Refusal(path), Contains("older sssval (format 4"));

    CHECK_THAT(Refusal((dir / "missing.bin").string()), Contains("missing.bin"));
    CHECK_THAT(Refusal(dir.string()), Contains("directory"));
}

TEST_CASE("A checkpoint of other results versions is refused: its samples are another estimate",
          "[checkpoint]") {
    const auto dir = Scratch("checkpoint_versions");
    const std::string good = (dir / "good.bin").string();
    WriteMcRenderCheckpoint(good, {{"seed", 3}}, SmallSums(), 1.0);
    const std::string bytes = ReadBytes(good);
    const std::string path = (dir / "other.bin").string();

    // The unaltered file reads (the rewrite below is what makes the difference).
    WriteBytes(path, Rewritten(bytes, "\"seed\":3", "\"seed\":4"));
    CHECK(Refusal(path) == "accepted");

    const std::string render_now = std::to_string(sssval::kRenderResultsVersion);
    const std::string render_other = std::to_string(sssval::kRenderResultsVersion + 1);
    REQUIRE(render_now.size() == render_other.size());
    WriteBytes(path, Rewritten(bytes, "\"render_results_version\":" + render_now,
                               "\"render_results_version\":" + render_other));
    CHECK_THAT(Refusal(path), Contains(path) &&
                                  Contains("render results version " + render_other) &&
                                  Contains("render again without --resume"));

    const std::string mc_now = std::to_string(sssval::kMcResultsVersion);
    const std::string mc_other = std::to_string(sssval::kMcResultsVersion + 1);
    REQUIRE(mc_now.size() == mc_other.size());
    WriteBytes(path, Rewritten(bytes, "\"mc_results_version\":" + mc_now,
                               "\"mc_results_version\":" + mc_other));
    CHECK_THAT(Refusal(path), Contains("(MC " + mc_other + ")"));

    // Written before checkpoints held their versions: the key is missing.
    WriteBytes(path, Rewritten(bytes, "\"render_results_version\"", "\"render_results_versioN\""));
    CHECK_THAT(Refusal(path), Contains("without its results versions"));
}

TEST_CASE("A checkpoint claiming a larger image than its sums hold is refused before allocating",
          "[checkpoint]") {
    const auto dir = Scratch("checkpoint_size");
    const std::string path = (dir / "huge.bin").string();
    // A consistent digest over a header that says 16384 x 16384 (about 80 GB of sums) but
    // holds none: only the size check stands between this file and the allocation.
    McRenderSums empty;
    empty.width = 16384;
    empty.height = 16384;
    WriteMcRenderCheckpoint(path, {{"seed", 1}}, empty, 0.0);
    CHECK_THAT(Refusal(path), Contains("disagrees with the header's image size"));
}

TEST_CASE("A checkpoint whose header and sums disagree is refused naming the file",
          "[checkpoint]") {
    // Each file has a valid digest (written by WriteMcRenderCheckpoint): only the consistency
    // checks of the reader stand between it and a resumed image.
    const auto dir = Scratch("checkpoint_consistency");
    const std::string path = (dir / "bad.bin").string();
    struct Bad {
        std::function<void(McRenderSums&)> change;
        std::string says;
    };
    const std::vector<Bad> bad = {
        {[](McRenderSums& s) { s.samples = 0; }, "samples = 0"},
        {[](McRenderSums& s) { s.paths = 11; }, "paths = 11 but samples 7 x pixels 6"},
        {[](McRenderSums& s) { s.samples = 8; }, "paths = 42 but samples 8"},
        {[](McRenderSums& s) { s.lost_paths = 43; }, "lost_paths = 43 exceeds paths = 42"},
        {[](McRenderSums& s) { s.sum[40] = -2.5e29; }, "radiance sum is negative (pixel 1)"},
        {[](McRenderSums& s) { s.sum2[3] = -1e-300; }, "radiance second moment is negative"},
        {[](McRenderSums& s) { s.odd_sum[45] = s.sum[45] * 2; },
         "odd-sample sum exceeds the full sum (pixel 1)"},
        {[](McRenderSums& s) { s.odd_sum2[3] = -1e-300; }, "odd-sample radiance second moment"},
        {[](McRenderSums& s) { s.geometry[10] = 8; }, "pixel 2: mask sum outside [0, samples]"},
        {[](McRenderSums& s) { s.geometry[5] = -1; }, "pixel 1: mask sum outside"},
        {[](McRenderSums& s) { s.geometry[9] = -0.5; }, "pixel 1: depth sum is negative"},
    };
    for (const Bad& b : bad) {
        INFO(b.says);
        McRenderSums sums = SmallSums();
        b.change(sums);
        WriteMcRenderCheckpoint(path, {{"seed", 3}}, sums, 1.0);
        CHECK_THAT(Refusal(path), Contains(path + ": ") && Contains(b.says));
    }
    WriteMcRenderCheckpoint(path, {{"seed", 3}}, SmallSums(), -1.0);
    CHECK_THAT(Refusal(path), Contains(path + ": ") && Contains("wall_seconds"));
}
