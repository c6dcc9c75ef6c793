#include "render/image_strip.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "render/image.h"
#include "render/png_io.h"

namespace sssval::render {

namespace {

constexpr int kMargin = 8;
constexpr int kBarHeight = 10;
constexpr int kLineGap = 3;
constexpr Rgb8 kBackground = {255, 255, 255};
constexpr Rgb8 kInk = {0, 0, 0};

}  // namespace

int StripScale(int width) {
    return std::clamp((160 + width - 1) / std::max(width, 1), 1, 8);
}

Canvas ComposeStrip(const std::vector<StripPanel>& panels, const std::string& caption) {
    if (panels.empty()) throw BadInput("image strip: no panels");
    const int w = panels[0].width, h = panels[0].height;
    for (const StripPanel& p : panels) {
        if (p.width != w || p.height != h) throw BadInput("image strip: panels of different sizes");
        if (p.pixels.size() != static_cast<std::size_t>(w) * h || w <= 0 || h <= 0)
            throw BadInput("image strip: panel '" + p.title + "' has the wrong number of pixels");
        if (p.bar.size() < 2)
            throw BadInput("image strip: panel '" + p.title + "' has no colour bar");
    }
    const int scale = StripScale(w);
    const int image_w = w * scale, image_h = h * scale;
    int cell_w = image_w;
    for (const StripPanel& p : panels) {
        cell_w = std::max({cell_w, TextWidth(p.title, 1),
                           TextWidth(p.bar_low + " " + p.bar_mid + " " + p.bar_high, 1)});
    }
    const int count = static_cast<int>(panels.size());
    const int width =
        std::max(kMargin + count * (cell_w + kMargin), TextWidth(caption, 1) + 2 * kMargin);
    const int caption_y = kMargin;
    const int title_y = caption_y + kGlyphHeight + 2 * kLineGap;
    const int image_y = title_y + kGlyphHeight + kLineGap;
    const int bar_y = image_y + image_h + kLineGap;
    const int label_y = bar_y + kBarHeight + kLineGap;
    const int height = label_y + kGlyphHeight + kMargin;

    if (width > kMaxImageDimension || height > kMaxImageDimension)
        throw BadInput("image strip: " + std::to_string(width) + "x" + std::to_string(height) +
                       " is larger than the PNG limit " + std::to_string(kMaxImageDimension));
    Canvas canvas(width, height, kBackground);
    DrawText(canvas, kMargin, caption_y, caption, 1, kInk);
    for (int k = 0; k < count; ++k) {
        const StripPanel& p = panels[k];
        const int x0 = kMargin + k * (cell_w + kMargin);
        DrawText(canvas, x0, title_y, p.title, 1, kInk);
        for (int y = 0; y < image_h; ++y)
            for (int x = 0; x < image_w; ++x)
                canvas.Set(x0 + x, image_y + y,
                           p.pixels[static_cast<std::size_t>(y / scale) * w + x / scale]);
        const std::size_t n = p.bar.size();
        for (int x = 0; x < image_w; ++x) {
            // Sample i covers [i, i+1) / n of the bar; the last column is the last colour.
            const std::size_t i = std::min(
                n - 1, static_cast<std::size_t>(x) * n / static_cast<std::size_t>(image_w));
            const Rgb8 colour = x == image_w - 1 ? p.bar[n - 1] : p.bar[i];
            for (int y = 0; y < kBarHeight; ++y) canvas.Set(x0 + x, bar_y + y, colour);
        }
        DrawText(canvas, x0, label_y, p.bar_low, 1, kInk);
        DrawText(canvas, x0 + (image_w - TextWidth(p.bar_mid, 1)) / 2, label_y, p.bar_mid, 1, kInk);
        DrawText(canvas, x0 + image_w - TextWidth(p.bar_high, 1), label_y, p.bar_high, 1, kInk);
    }
    return canvas;
}

std::vector<Rgb8> ToneMapPixels(const std::vector<float>& rgb, double exposure) {
    std::vector<Rgb8> out(rgb.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int c = 0; c < 3; ++c) out[i][c] = ToneMapToSrgb8(rgb[3 * i + c], exposure);
    return out;
}

std::vector<Rgb8> ToneMapBar(double exposure, int n) {
    std::vector<Rgb8> out(static_cast<std::size_t>(n));
    const double top = std::exp2(-exposure);
    for (int i = 0; i < n; ++i) {
        const std::uint8_t v = ToneMapToSrgb8(top * i / (n - 1), exposure);
        out[static_cast<std::size_t>(i)] = {v, v, v};
    }
    return out;
}

}  // namespace sssval::render
