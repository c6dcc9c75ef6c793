// AovImage: layers by name, with and without standard errors, bounded sizes, clear errors.
#include <catch2/catch.hpp>

#include "render/image.h"

using Catch::Contains;
using namespace sssval::render;

TEST_CASE("AovImage stores named layers, with standard errors where asked", "[image]") {
    AovImage image(4, 3);
    CHECK(image.PixelCount() == 12);
    image.AddLayer("beauty");
    image.AddLayer("mask", false);
    REQUIRE(image.Layers().size() == 2);
    CHECK(image.Layers()[0].name == "beauty");  // insertion order
    CHECK(image.Layer("beauty").mean.size() == 36);
    CHECK(image.Layer("beauty").HasStdError());
    CHECK_FALSE(image.Layer("mask").HasStdError());
    CHECK(image.Layer("mask").std_error.empty());

    image.SetMean("beauty", 3, 2, {1.f, 2.f, 3.f});
    image.SetStdError("beauty", 0, 1, {0.5f, 0.25f, 0.125f});
    CHECK(image.Mean("beauty", 3, 2) == RgbF{1.f, 2.f, 3.f});
    CHECK(image.Mean("beauty", 2, 2) == RgbF{0.f, 0.f, 0.f});
    CHECK(image.StdError("beauty", 0, 1) == RgbF{0.5f, 0.25f, 0.125f});
    // Row-major from the top-left, RGB interleaved.
    CHECK(image.Index(3, 2, 1) == (2 * 4 + 3) * 3 + 1);
    CHECK(image.Layer("beauty").mean[image.Index(3, 2, 2)] == 3.f);

    CHECK_THROWS_WITH(image.StdError("mask", 0, 0), Contains("has no standard error"));
    CHECK_THROWS_WITH(image.Layer("depth"), "no layer 'depth' (layers: beauty, mask)");
    CHECK_THROWS_AS(image.Mean("beauty", 4, 0), std::out_of_range);
    CHECK_THROWS_AS(image.Mean("beauty", 0, -1), std::out_of_range);
}

TEST_CASE("AovImage refuses bad names, duplicates and sizes", "[image]") {
    AovImage image(1, 1);
    image.AddLayer("sss_front");
    CHECK_THROWS_WITH(image.AddLayer("sss_front"), "duplicate layer 'sss_front'");
    for (const char* bad : {"", "Beauty", "a.b", "beauty_stderr", "x y"})
        CHECK_THROWS_WITH(image.AddLayer(bad), Contains("bad layer name"));
    CHECK(IsValidLayerName("spec2"));
    CHECK_THROWS_WITH(AovImage(0, 5), Contains("kMaxImageDimension"));
    CHECK_THROWS_WITH(AovImage(5, kMaxImageDimension + 1), Contains("outside [1, 16384]"));
}
