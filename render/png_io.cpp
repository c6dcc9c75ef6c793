#include "render/png_io.h"

#include <png.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "render/image.h"

namespace sssval::render {
namespace {

void CheckSize(const std::string& path, std::size_t length, int width, int height, int channels) {
    if (width < 1 || height < 1 || width > kMaxImageDimension || height > kMaxImageDimension)
        throw BadInput("cannot write " + path + ": image size " + std::to_string(width) + " x " +
                       std::to_string(height) + " outside [1, " +
                       std::to_string(kMaxImageDimension) + "] per side (kMaxImageDimension)");
    const std::size_t expected = static_cast<std::size_t>(width) * height * channels;
    if (length != expected)
        throw BadInput("cannot write " + path + ": " + std::to_string(length) + " values for a " +
                       std::to_string(width) + " x " + std::to_string(height) + " image of " +
                       std::to_string(channels) + " channels (expected " +
                       std::to_string(expected) + ")");
}

// libpng's simplified API (png_image_*) handles its own errors (no setjmp here) and encodes
// in memory; the bytes are then written atomically.
void Encode(const std::string& path, const std::uint8_t* pixels, int width, int height,
            png_uint_32 format) {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(width);
    image.height = static_cast<png_uint_32>(height);
    image.format = format;
    png_alloc_size_t size = 0;
    if (!png_image_write_to_memory(&image, nullptr, &size, 0, pixels, 0, nullptr))
        throw std::runtime_error("cannot write " + path + ": libpng: " + image.message);
    std::string bytes(size, '\0');
    if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, pixels, 0, nullptr))
        throw std::runtime_error("cannot write " + path + ": libpng: " + image.message);
    bytes.resize(size);
    WriteFileAtomically(path, bytes);
}

}  // namespace

std::uint8_t ToneMapToSrgb8(double value, double exposure) {
    if (!std::isfinite(value) || !std::isfinite(exposure))
        throw BadInput("tone map: value " + std::to_string(value) + ", exposure " +
                       std::to_string(exposure) + " must be finite");
    double e = value * std::exp2(exposure);
    e = e < 0.0 ? 0.0 : (e > 1.0 ? 1.0 : e);
    // sRGB transfer function, IEC 61966-2-1:1999.
    const double s = e <= 0.0031308 ? 12.92 * e : 1.055 * std::pow(e, 1.0 / 2.4) - 0.055;
    return static_cast<std::uint8_t>(std::floor(255.0 * s + 0.5));
}

void WritePng(const std::string& path, std::span<const float> rgb, int width, int height,
              double exposure) {
    CheckSize(path, rgb.size(), width, height, 3);
    if (!std::isfinite(exposure))
        throw BadInput("cannot write " + path + ": exposure must be finite");
    std::vector<std::uint8_t> bytes(rgb.size());
    for (std::size_t i = 0; i < rgb.size(); ++i) {
        if (!std::isfinite(rgb[i])) {
            const std::size_t pixel = i / 3;
            throw BadInput("cannot write " + path + ": pixel (" + std::to_string(pixel % width) +
                           ", " + std::to_string(pixel / width) + ") channel " + "RGB"[i % 3] +
                           " is " + std::to_string(rgb[i]));
        }
        bytes[i] = ToneMapToSrgb8(rgb[i], exposure);
    }
    Encode(path, bytes.data(), width, height, PNG_FORMAT_RGB);
}

void WritePngRgba8(const std::string& path, std::span<const std::uint8_t> rgba, int width,
                   int height) {
    CheckSize(path, rgba.size(), width, height, 4);
    Encode(path, rgba.data(), width, height, PNG_FORMAT_RGBA);
}

Rgba8Image ReadPngRgba8(const std::string& path) {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path.c_str()))
        throw BadInput(path + ": not a readable PNG file (" + image.message + ")");
    if (image.width < 1 || image.height < 1 || image.width > kMaxImageDimension ||
        image.height > kMaxImageDimension) {
        png_image_free(&image);
        throw BadInput(path + ": image " + std::to_string(image.width) + " x " +
                       std::to_string(image.height) + " outside [1, " +
                       std::to_string(kMaxImageDimension) + "] per side (kMaxImageDimension)");
    }
    image.format = PNG_FORMAT_RGBA;
    Rgba8Image out;
    out.width = static_cast<int>(image.width);
    out.height = static_cast<int>(image.height);
    out.rgba.resize(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr))
        throw BadInput(path + ": corrupt PNG file (" + image.message + ")");
    return out;
}

}  // namespace sssval::render
