// PNG previews: the stated tone map (exposure, clamp, sRGB) gives the expected bytes, which
// libpng decodes back unchanged; RGBA writes are exact; bad input writes nothing.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "render/png_io.h"
#include "tests/render/render_test_files.h"

using Catch::Contains;
using Catch::StartsWith;
using namespace sssval::render;
namespace fs = std::filesystem;
using namespace sssval::render::test;

TEST_CASE("The tone map is exposure, clamp and the sRGB curve", "[png]") {
    // Expected bytes from the sRGB definition evaluated by hand:
    // 0.5 -> 1.055 * 0.5^(1/2.4) - 0.055 = 0.735357 -> 187.52 -> 188;
    // 0.18 -> 0.461374 -> 117.65 -> 118; 0.001 (linear segment) -> 12.92e-3 * 255 = 3.29 -> 3.
    CHECK(ToneMapToSrgb8(0.0, 0.0) == 0);
    CHECK(ToneMapToSrgb8(1.0, 0.0) == 255);
    CHECK(ToneMapToSrgb8(0.5, 0.0) == 188);
    CHECK(ToneMapToSrgb8(0.18, 0.0) == 118);
    CHECK(ToneMapToSrgb8(0.001, 0.0) == 3);
    CHECK(ToneMapToSrgb8(7.0, 0.0) == 255);   // clamped
    CHECK(ToneMapToSrgb8(-1.0, 0.0) == 0);    // clamped
    CHECK(ToneMapToSrgb8(0.25, 1.0) == 188);  // one stop up: 0.5
    CHECK(ToneMapToSrgb8(1.0, -1.0) == 188);  // one stop down: 0.5
    CHECK_THROWS_AS(ToneMapToSrgb8(std::nan(""), 0.0), std::invalid_argument);
    CHECK_THROWS_AS(ToneMapToSrgb8(0.5, std::numeric_limits<double>::infinity()),
                    std::invalid_argument);
}

TEST_CASE("WritePng writes the tone-mapped bytes; libpng reads them back", "[png]") {
    const fs::path dir = Scratch("png");
    const std::string path = (dir / "preview.png").string();
    // 3 x 2 pixels, row-major from the top-left.
    const std::vector<float> rgb{0.0f, 0.5f, 1.0f, 0.18f, 0.001f, 7.0f, -1.0f, 0.5f, 0.18f,
                                 1.0f, 1.0f, 1.0f, 0.25f, 0.0f,   0.5f, 0.0f,  0.0f, 0.0f};
    WritePng(path, rgb, 3, 2, 0.0);
    const Rgba8Image back = ReadPngRgba8(path);
    REQUIRE(back.width == 3);
    REQUIRE(back.height == 2);
    const std::vector<std::uint8_t> expected{0,   188, 255, 255, 118, 3,   255, 255,
                                             0,   188, 118, 255, 255, 255, 255, 255,
                                             137, 0,   188, 255, 0,   0,   0,   255};
    CHECK(back.rgba == expected);
    // 0.25 -> 1.055 * 0.25^(1/2.4) - 0.055 = 0.537099 -> 136.96 -> 137 (pixel (1, 1) red).
    WritePng(path, rgb, 3, 2, 1.0);  // one stop brighter: 0.25 -> 0.5 -> 188
    CHECK(ReadPngRgba8(path).rgba[16] == 188);
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
}

TEST_CASE("WritePngRgba8 writes its bytes exactly", "[png]") {
    const fs::path dir = Scratch("rgba");
    const std::string path = (dir / "strip.png").string();
    std::vector<std::uint8_t> rgba(4 * 5 * 3);
    for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = static_cast<std::uint8_t>(i * 37 + 11);
    WritePngRgba8(path, rgba, 5, 3);
    const Rgba8Image back = ReadPngRgba8(path);
    CHECK(back.width == 5);
    CHECK(back.height == 3);
    CHECK(back.rgba == rgba);
}

TEST_CASE("PNG: bad input is refused and writes nothing", "[png]") {
    const fs::path dir = Scratch("png_bad");
    const std::string path = (dir / "x.png").string();
    std::vector<float> rgb(3 * 4, 0.5f);
    rgb[7] = std::numeric_limits<float>::quiet_NaN();  // pixel (2, 0) channel G
    CHECK_THROWS_WITH(WritePng(path, rgb, 4, 1), Contains("pixel (2, 0) channel G is"));
    CHECK_THROWS_WITH(WritePng(path, rgb, 2, 1), Contains("12 values for a 2 x 1 image"));
    CHECK_THROWS_WITH(WritePngRgba8(path, std::vector<std::uint8_t>(4), 0, 1),
                      Contains("kMaxImageDimension"));
    CHECK_FALSE(fs::exists(path));
    std::ofstream(dir / "bad.png") << "not a png";
    CHECK_THROWS_WITH(ReadPngRgba8((dir / "bad.png").string()),
                      StartsWith((dir / "bad.png").string() + ": not a readable PNG file"));
    CHECK_THROWS_WITH(ReadPngRgba8((dir / "none.png").string()),
                      StartsWith((dir / "none.png").string() + ": not a readable PNG file"));
}
