#include "render/image.h"

#include <stdexcept>

#include "core/errors.h"

namespace sssval::render {
namespace {

constexpr std::string_view kStdErrorSuffix = "_stderr";

void CheckPixel(const AovImage& image, int x, int y) {
    if (x < 0 || y < 0 || x >= image.Width() || y >= image.Height())
        throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                ") outside the " + std::to_string(image.Width()) + " x " +
                                std::to_string(image.Height()) + " image");
}

}  // namespace

bool IsValidLayerName(std::string_view name) {
    if (name.empty()) return false;
    for (char c : name)
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
    return !(name.size() >= kStdErrorSuffix.size() &&
             name.substr(name.size() - kStdErrorSuffix.size()) == kStdErrorSuffix);
}

AovImage::AovImage(int width, int height) : width_(width), height_(height) {
    if (width < 1 || height < 1 || width > kMaxImageDimension || height > kMaxImageDimension)
        throw BadInput("image size " + std::to_string(width) + " x " + std::to_string(height) +
                       " outside [1, " + std::to_string(kMaxImageDimension) +
                       "] per side (kMaxImageDimension)");
}

AovLayer& AovImage::AddLayer(const std::string& name, bool with_std_error) {
    if (!IsValidLayerName(name))
        throw BadInput("bad layer name '" + name + "': use [a-z0-9_]+, not ending in _stderr");
    if (HasLayer(name)) throw BadInput("duplicate layer '" + name + "'");
    AovLayer layer;
    layer.name = name;
    layer.mean.assign(3 * PixelCount(), 0.0f);
    if (with_std_error) layer.std_error.assign(3 * PixelCount(), 0.0f);
    layers_.push_back(std::move(layer));
    return layers_.back();
}

bool AovImage::HasLayer(std::string_view name) const {
    for (const AovLayer& l : layers_)
        if (l.name == name) return true;
    return false;
}

const AovLayer& AovImage::Layer(std::string_view name) const {
    for (const AovLayer& l : layers_)
        if (l.name == name) return l;
    std::string names;
    for (const AovLayer& l : layers_) names += (names.empty() ? "" : ", ") + l.name;
    throw BadInput("no layer '" + std::string(name) +
                   "' (layers: " + (names.empty() ? "none" : names) + ")");
}

AovLayer& AovImage::Layer(std::string_view name) {
    return const_cast<AovLayer&>(static_cast<const AovImage&>(*this).Layer(name));
}

RgbF AovImage::Mean(std::string_view layer, int x, int y) const {
    CheckPixel(*this, x, y);
    const std::vector<float>& v = Layer(layer).mean;
    const std::size_t i = Index(x, y, 0);
    return {v[i], v[i + 1], v[i + 2]};
}

void AovImage::SetMean(std::string_view layer, int x, int y, const RgbF& value) {
    CheckPixel(*this, x, y);
    std::vector<float>& v = Layer(layer).mean;
    const std::size_t i = Index(x, y, 0);
    for (int c = 0; c < 3; ++c) v[i + c] = value[c];
}

RgbF AovImage::StdError(std::string_view layer, int x, int y) const {
    CheckPixel(*this, x, y);
    const AovLayer& l = Layer(layer);
    if (!l.HasStdError()) throw BadInput("layer '" + l.name + "' has no standard error");
    const std::size_t i = Index(x, y, 0);
    return {l.std_error[i], l.std_error[i + 1], l.std_error[i + 2]};
}

void AovImage::SetStdError(std::string_view layer, int x, int y, const RgbF& value) {
    CheckPixel(*this, x, y);
    AovLayer& l = Layer(layer);
    if (!l.HasStdError()) throw BadInput("layer '" + l.name + "' has no standard error");
    const std::size_t i = Index(x, y, 0);
    for (int c = 0; c < 3; ++c) l.std_error[i + c] = value[c];
}

}  // namespace sssval::render
