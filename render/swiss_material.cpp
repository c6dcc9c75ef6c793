#include "render/swiss_material.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/fresnel.h"

namespace sssval::render {

const char* LayerName(int layer) {
    static constexpr const char* kNames[kSssLayers] = {"top", "middle", "bottom"};
    return kNames[layer];
}

SwissMaterial PhysicalMaterial(const scene::TranslucentMaterial& m, const std::string& model) {
    SwissMaterial s;
    s.eta = m.eta;
    SssLayer& top = s.layers[kTop];
    top.weight = 1.0;
    top.model = model;
    for (int c = 0; c < 3; ++c) {
        OpticalParams p;
        p.sigma_a = m.mua[c];
        p.sigma_s = m.mus[c];
        p.g = m.g[c];
        p.eta = m.eta;
        top.channels[c] = p;
    }
    return s;
}

double Screen(double a, double b) {
    if (a < 1.0 && b < 1.0) return a + b - a * b;
    return std::max(a, b);
}

double LobeFresnel(const PhongLobe& lobe, double cos_o) {
    return FresnelReflectance(cos_o, 1.0 / lobe.ior);
}

double PhongShape(double exponent, double cos_alpha) {
    if (!(cos_alpha > 0.0)) return 0.0;
    return (exponent + 2.0) / (2.0 * std::numbers::pi) * std::pow(cos_alpha, exponent);
}

double Compose(Layering layering, double spec1, double f1, double spec2, double f2, double base) {
    if (layering == Layering::kAdditive) return spec1 + spec2 + base;
    return spec1 + (1.0 - f1) * (spec2 + (1.0 - f2) * base);
}

}  // namespace sssval::render
