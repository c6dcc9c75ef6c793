// False-colour maps (endpoints and midpoints against the published tables), the bitmap font
// and the strip layout (render/false_colour.h, render/bitmap_font.h, render/image_strip.h).
#include <catch2/catch.hpp>
#include <cmath>

#include "render/bitmap_font.h"
#include "render/false_colour.h"
#include "render/image_strip.h"

using namespace sssval::render;

TEST_CASE("the diverging map has ColorBrewer RdBu's ends and neutral midpoint", "[colour]") {
    CHECK(DivergingColour(0.0) == Rgb8{5, 48, 97});        // #053061, most negative: blue
    CHECK(DivergingColour(0.5) == Rgb8{247, 247, 247});    // #f7f7f7, zero error
    CHECK(DivergingColour(1.0) == Rgb8{103, 0, 31});       // #67001f, most positive: red
    CHECK(DivergingColour(0.1) == Rgb8{33, 102, 172});     // #2166ac, a control point
    CHECK(DivergingColour(-3.0) == DivergingColour(0.0));  // clamped
    CHECK(DivergingColour(std::nan("")) == DivergingColour(0.5));
    // The signed range: -50 % and +50 % are the ends, 0 the middle, beyond clamps.
    CHECK(SignedErrorColour(-0.5, 0.5) == DivergingColour(0.0));
    CHECK(SignedErrorColour(0.0, 0.5) == Rgb8{247, 247, 247});
    CHECK(SignedErrorColour(0.5, 0.5) == DivergingColour(1.0));
    CHECK(SignedErrorColour(2.0, 0.5) == DivergingColour(1.0));
    // Halfway between control points 5 and 6 (t = 0.55): the rounded mean of their bytes.
    CHECK(DivergingColour(0.55) == Rgb8{250, 233, 223});
}

TEST_CASE("viridis has matplotlib's ends and midpoint", "[colour]") {
    CHECK(ViridisColour(0.0) == Rgb8{68, 1, 84});     // #440154
    CHECK(ViridisColour(0.5) == Rgb8{33, 145, 140});  // #21918c
    CHECK(ViridisColour(1.0) == Rgb8{253, 231, 37});  // #fde725
    CHECK(MagnitudeColour(5.0, 5.0) == ViridisColour(1.0));
    CHECK(MagnitudeColour(50.0, 5.0) == ViridisColour(1.0));
    CHECK(MagnitudeColour(2.5, 5.0) == ViridisColour(0.5));
    // Luminance increases monotonically along viridis (its design property).
    double previous = -1;
    for (int i = 0; i <= 64; ++i) {
        const Rgb8 c = ViridisColour(i / 64.0);
        const double y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        CHECK(y > previous);
        previous = y;
    }
}

TEST_CASE("magma has matplotlib's ends and midpoint and brightens monotonically", "[colour]") {
    CHECK(MagmaColour(0.0) == Rgb8{0, 0, 4});        // #000004
    CHECK(MagmaColour(0.5) == Rgb8{183, 55, 121});   // #b73779, matplotlib's entry 128
    CHECK(MagmaColour(1.0) == Rgb8{252, 253, 191});  // #fcfdbf
    CHECK(MagmaColour(-1.0) == MagmaColour(0.0));
    CHECK(MagmaColour(2.0) == MagmaColour(1.0));
    CHECK(MagmaColour(std::nan("")) == MagmaColour(0.0));
    double previous = -1;
    for (int i = 0; i <= 64; ++i) {
        const Rgb8 c = MagmaColour(i / 64.0);
        const double y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        CHECK(y > previous);
        previous = y;
    }
}

TEST_CASE("the bitmap font draws known glyphs", "[colour]") {
    CHECK(GlyphPixel('-', 0, 3));
    CHECK_FALSE(GlyphPixel('-', 0, 2));
    CHECK(GlyphPixel('l', 0, 6) == GlyphPixel('L', 0, 6));  // lower case drawn as upper
    CHECK(GlyphPixel('~', 0, 0));                           // no glyph: a hollow box
    CHECK_FALSE(GlyphPixel('~', 2, 3));
    CHECK(TextWidth("ab", 2) == 2 * 11);
    Canvas canvas(20, 10, {255, 255, 255});
    DrawText(canvas, 1, 1, "I", 1, {0, 0, 0});
    CHECK(canvas.Get(3, 1) == Rgb8{0, 0, 0});        // I's top bar
    CHECK(canvas.Get(1, 1) == Rgb8{255, 255, 255});  // left of it
}

TEST_CASE("a strip places each panel, its colour bar and its labels", "[colour]") {
    auto panel = [](const std::string& title, Rgb8 colour) {
        return StripPanel{
            title, 40, 20, std::vector<Rgb8>(40 * 20, colour), {{0, 0, 255}, {255, 0, 0}},
            "0",   "", "1"};
    };
    const Canvas c = ComposeStrip({panel("a", {10, 20, 30}), panel("b", {200, 100, 0})}, "caption");
    const int scale = StripScale(40);  // ceil(160 / 40) = 4
    CHECK(scale == 4);
    CHECK(c.width == 8 + 2 * (160 + 8));
    // The image of the first panel starts below caption and title lines at x = 8.
    const int image_y = 8 + 7 + 6 + 7 + 3;
    CHECK(c.Get(8, image_y) == Rgb8{10, 20, 30});
    CHECK(c.Get(8 + 159, image_y + 79) == Rgb8{10, 20, 30});
    CHECK(c.Get(8 + 168, image_y) == Rgb8{200, 100, 0});
    // The colour bar under it: left end the first colour, right end the last.
    const int bar_y = image_y + 80 + 3;
    CHECK(c.Get(8, bar_y) == Rgb8{0, 0, 255});
    CHECK(c.Get(8 + 159, bar_y + 9) == Rgb8{255, 0, 0});
    CHECK_THROWS_AS(ComposeStrip({}, "x"), std::invalid_argument);
    StripPanel wrong = panel("c", {0, 0, 0});
    wrong.pixels.pop_back();
    CHECK_THROWS_AS(ComposeStrip({wrong}, "x"), std::invalid_argument);
}

TEST_CASE("the tone-map bar spans 0 .. 2^-exposure", "[colour]") {
    const std::vector<Rgb8> bar = ToneMapBar(1.0, 5);
    CHECK(bar.front() == Rgb8{0, 0, 0});
    CHECK(bar.back() == Rgb8{255, 255, 255});
    // 0.25 linear at exposure 1 -> e = 0.5 -> sRGB 0.7354 -> 188
    CHECK(bar[2] == Rgb8{188, 188, 188});
    CHECK(ToneMapPixels({0.5f, 0.0f, 2.0f}, 1.0) == std::vector<Rgb8>{{255, 0, 255}});
}
