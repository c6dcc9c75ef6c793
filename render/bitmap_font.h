#pragma once
// A tiny built-in 5x7 bitmap font for the labels of image strips and colour bars: upper-case
// letters (lower case is drawn as upper case), digits and the punctuation the labels use.
// Drawn by this project (no font file, no licence to track); legible from scale 1.

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace sssval::render {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = kGlyphWidth + 1;  ///< one column of space between glyphs

/// \brief Whether the glyph of character ch (after upper-casing) has pixel (x, y) set;
///        characters without a glyph draw as a hollow box.
bool GlyphPixel(char ch, int x, int y);

/// \brief Width in pixels of text drawn at scale (the last glyph without its trailing space).
int TextWidth(std::string_view text, int scale);

/// An 8-bit RGBA canvas, row-major from the top-left (render/png_io.h WritePngRgba8).
struct Canvas {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    Canvas(int w, int h, std::array<std::uint8_t, 3> background);
    /// \brief Sets a pixel (opaque); outside the canvas is ignored.
    void Set(int x, int y, std::array<std::uint8_t, 3> colour);
    std::array<std::uint8_t, 3> Get(int x, int y) const;
};

/// \brief Draws text with its top-left at (x, y), each font pixel a scale x scale square.
void DrawText(Canvas& canvas, int x, int y, std::string_view text, int scale,
              std::array<std::uint8_t, 3> colour);

}  // namespace sssval::render
