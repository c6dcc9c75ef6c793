#include "render/environment_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/errors.h"
#include "render/exr_io.h"

namespace sssval::render {
namespace {

const AovLayer& MapLayer(const std::string& path, const AovImage& image) {
    for (const char* name : {"rgb", "beauty"})
        if (image.HasLayer(name)) return image.Layer(name);
    if (image.Layers().size() == 1) return image.Layers().front();
    std::string names;
    for (const AovLayer& l : image.Layers()) names += (names.empty() ? "" : ", ") + l.name;
    throw BadInput(path +
                   ": an environment map needs channels R, G, B, a layer "
                   "'beauty' or a single layer; layers here: " +
                   names);
}

}  // namespace

EnvironmentMap EnvironmentMap::FromScene(const scene::Environment& environment) {
    EnvironmentMap map;
    map.kind_ = environment.kind;
    map.upper_hemisphere_only_ = environment.upper_hemisphere_only;
    const double up_length = Length(environment.up);
    if (!(up_length > 0) || !std::isfinite(up_length))
        throw BadInput("environment: up must be a direction of non-zero length");
    map.up_ = (1.0 / up_length) * environment.up;
    switch (environment.kind) {
        case scene::Environment::Kind::kNone:
            break;
        case scene::Environment::Kind::kConstant:
            for (double r : environment.radiance)
                if (!(r >= 0) || !std::isfinite(r))
                    throw BadInput("environment: radiance must be finite and >= 0");
            map.radiance_ = environment.radiance;
            break;
        case scene::Environment::Kind::kLatLong: {
            if (!(environment.scale >= 0) || !std::isfinite(environment.scale) ||
                !std::isfinite(environment.rotation_deg))
                throw BadInput(environment.path + ": scale must be >= 0 and rotation finite");
            const ExrFile file = ReadExr(environment.path);
            const AovLayer& layer = MapLayer(environment.path, file.image);
            map.width_ = file.image.Width();
            map.height_ = file.image.Height();
            for (std::size_t k = 0; k < layer.mean.size(); ++k) {
                const float t = layer.mean[k];
                if (!(t >= 0) || !std::isfinite(t)) {
                    const std::size_t pixel = k / 3;
                    throw BadInput(
                        environment.path + ": texel (" + std::to_string(pixel % map.width_) + ", " +
                        std::to_string(pixel / map.width_) + ") of layer '" + layer.name + "' is " +
                        std::to_string(t) + " (radiance must be finite and >= 0)");
                }
            }
            map.texels_ = layer.mean;
            map.scale_ = environment.scale;
            const double rotation = environment.rotation_deg * (std::numbers::pi / 180.0);
            map.cos_rotation_ = std::cos(rotation);
            map.sin_rotation_ = std::sin(rotation);
            break;
        }
    }
    return map;
}

bool EnvironmentMap::IsBlack() const {
    switch (kind_) {
        case scene::Environment::Kind::kNone:
            return true;
        case scene::Environment::Kind::kConstant:
            return radiance_ == scene::Rgb{0.0, 0.0, 0.0};
        case scene::Environment::Kind::kLatLong:
            return scale_ == 0.0 ||
                   std::all_of(texels_.begin(), texels_.end(), [](float t) { return t == 0; });
    }
    return true;
}

scene::Rgb EnvironmentMap::Radiance(const Vec3& direction) const {
    if (kind_ == scene::Environment::Kind::kNone) return {0.0, 0.0, 0.0};
    if (upper_hemisphere_only_ && !(Dot(direction, up_) > 0)) return {0.0, 0.0, 0.0};
    if (kind_ == scene::Environment::Kind::kConstant) return radiance_;
    return LatLong(direction);
}

scene::Rgb EnvironmentMap::Texel(int i, int j) const {
    const std::size_t k = (static_cast<std::size_t>(j) * width_ + i) * 3;
    return {texels_[k], texels_[k + 1], texels_[k + 2]};
}

scene::Rgb EnvironmentMap::LatLong(const Vec3& world) const {
    // Into the map's frame: R_y(-rotation) applied to the world direction.
    const Vec3 d{cos_rotation_ * world.x - sin_rotation_ * world.z, world.y,
                 sin_rotation_ * world.x + cos_rotation_ * world.z};
    constexpr double kPi = std::numbers::pi;
    double u = std::atan2(d.x, -d.z) / (2.0 * kPi);  // in [-1/2, 1/2]
    if (u < 0) u += 1.0;
    const double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / kPi;
    // Continuous texel coordinates with texel centres at integers.
    const double x = u * width_ - 0.5;
    const double y = v * height_ - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const double fx = x - x0, fy = y - y0;
    auto wrap = [&](double i) {
        const int n = static_cast<int>(i) % width_;
        return n < 0 ? n + width_ : n;
    };
    auto clamp_row = [&](double j) { return static_cast<int>(std::clamp(j, 0.0, height_ - 1.0)); };
    const int i0 = wrap(x0), i1 = wrap(x0 + 1.0);
    const int j0 = clamp_row(y0), j1 = clamp_row(y0 + 1.0);
    const scene::Rgb a = Texel(i0, j0), b = Texel(i1, j0), c = Texel(i0, j1), e = Texel(i1, j1);
    scene::Rgb out;
    for (int k = 0; k < 3; ++k) {
        const double top = (1.0 - fx) * a[k] + fx * b[k];
        const double bottom = (1.0 - fx) * c[k] + fx * e[k];
        out[k] = scale_ * ((1.0 - fy) * top + fy * bottom);
    }
    return out;
}

}  // namespace sssval::render
