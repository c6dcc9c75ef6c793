#include "render/false_colour.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace sssval::render {

namespace {

// ColorBrewer RdBu, reversed (blue first): matplotlib's _RdBu_data * 255, exact bytes.
constexpr Rgb8 kDiverging[11] = {{5, 48, 97},     {33, 102, 172},  {67, 147, 195},  {146, 197, 222},
                                 {209, 229, 240}, {247, 247, 247}, {253, 219, 199}, {244, 165, 130},
                                 {214, 96, 77},   {178, 24, 43},   {103, 0, 31}};

// viridis at t = i / 16 (matplotlib's colormaps["viridis"](i / 16), rounded to bytes).
constexpr Rgb8 kViridis[17] = {
    {68, 1, 84},    {72, 24, 106},  {71, 45, 123},  {66, 64, 134},  {59, 82, 139},  {51, 99, 141},
    {44, 114, 142}, {38, 130, 142}, {33, 145, 140}, {31, 160, 136}, {40, 174, 128}, {63, 188, 115},
    {94, 201, 98},  {132, 212, 75}, {173, 220, 48}, {216, 226, 25}, {253, 231, 37}};

// magma (van der Walt and Smith, CC0), the map the FLIP papers show their error maps in: 17
// samples of matplotlib's 256-entry table (entries round(k 255 / 16)), #000004 to #fcfdbf.
constexpr Rgb8 kMagma[17] = {{0, 0, 4},      {10, 8, 34},     {29, 17, 71},    {54, 16, 107},
                             {81, 18, 124},  {106, 28, 129},  {131, 38, 129},  {156, 46, 127},
                             {183, 55, 121}, {207, 64, 112},  {229, 80, 100},  {244, 105, 92},
                             {251, 135, 97}, {254, 165, 113}, {254, 194, 135}, {253, 224, 161},
                             {252, 253, 191}};

template <std::size_t N>
Rgb8 Interpolate(const Rgb8 (&table)[N], double t) {
    t = std::clamp(t, 0.0, 1.0);
    const double position = t * static_cast<double>(N - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(position), N - 2);
    const double f = position - static_cast<double>(i);
    Rgb8 out{};
    for (int c = 0; c < 3; ++c) {
        const double v = (1.0 - f) * table[i][c] + f * table[i + 1][c];
        out[c] = static_cast<std::uint8_t>(std::floor(v + 0.5));
    }
    return out;
}

}  // namespace

Rgb8 DivergingColour(double t) {
    return Interpolate(kDiverging, std::isnan(t) ? 0.5 : t);
}

Rgb8 ViridisColour(double t) {
    return Interpolate(kViridis, std::isnan(t) ? 0.0 : t);
}

Rgb8 MagmaColour(double t) {
    return Interpolate(kMagma, std::isnan(t) ? 0.0 : t);
}

Rgb8 SignedErrorColour(double v, double range) {
    return DivergingColour(0.5 + 0.5 * v / range);
}

Rgb8 MagnitudeColour(double v, double range) {
    return ViridisColour(v / range);
}

}  // namespace sssval::render
