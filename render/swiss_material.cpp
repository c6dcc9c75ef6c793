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

ModelVariant ParseModelVariant(const std::string& name) {
    const std::string suffix = kAutoThicknessSuffix;
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        return {name.substr(0, name.size() - suffix.size()), true};
    return {name, false};
}

SwissMaterial PhysicalMaterial(const scene::TranslucentMaterial& m, const std::string& model) {
    SwissMaterial s;
    s.eta = m.Eta();
    SssLayer& top = s.layers[kTop];
    top.weight = 1.0;
    const ModelVariant variant = ParseModelVariant(model);
    top.model = variant.model;
    top.auto_thickness = variant.auto_thickness;
    for (std::size_t c = 0; c < 3; ++c) top.channels[c] = ModelParams(m.channels[c], 1.0);
    return s;
}

SwissMaterial FromSpec(const scene::SwissSpec& spec, double eta) {
    SwissMaterial s;
    s.eta = eta;
    for (int l = 0; l < kSssLayers; ++l) {
        const scene::SwissLayerSpec& in = spec.layers[l];
        SssLayer& out = s.layers[l];
        out.weight = in.weight;
        out.front_weight = in.front_weight;
        out.back_weight = in.back_weight;
        out.model = in.model;
        out.thickness = in.thickness;
        out.auto_thickness = in.auto_thickness;
        for (std::size_t c = 0; c < 3; ++c) {
            out.channels[c].sigma_a = in.media[c].sigma_a;
            out.channels[c].sigma_s = in.media[c].sigma_s;
            out.channels[c].g = in.media[c].g;
            out.channels[c].eta = eta;
        }
    }
    s.single_scattering = spec.single_scattering;
    s.diffuse_color = spec.diffuse_color;
    s.diffuse_weight = spec.diffuse_weight;
    s.blend = spec.blend_add ? Blend::kAdd : Blend::kScreen;
    for (int k = 0; k < 2; ++k) {
        s.lobes[k].color = spec.lobes[k].color;
        s.lobes[k].weight = spec.lobes[k].weight;
        s.lobes[k].exponent = spec.lobes[k].exponent;
        s.lobes[k].ior = spec.lobes[k].ior;
        s.lobes[k].traced = spec.lobes[k].traced;
    }
    s.layering = spec.additive ? Layering::kAdditive : Layering::kLayered;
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
