#include "mc/layer_stack.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/errors.h"
#include "core/format.h"

namespace sssval::mc {

void LayerStack::Validate() const {
    ValidateIndex("n_above", n_above);
    if (layers.empty()) throw BadInput("layers: must hold at least one layer");
    if (layers.size() > kMaxLayers)
        throw BadInput("layers: " + std::to_string(layers.size()) +
                       " layers exceed the layer-count limit of " + std::to_string(kMaxLayers));
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const Layer& layer = layers[i];
        const std::string name = "layers[" + std::to_string(i) + "].";
        layer.Validate(name);  // the medium's one set of checks, documented range included
        const bool last = i + 1 == layers.size();
        if (std::isnan(layer.thickness) || layer.thickness <= 0)
            RejectValue(name + "thickness", layer.thickness, "must be > 0");
        if (!last && std::isinf(layer.thickness))
            RejectValue(name + "thickness", layer.thickness,
                        "must be finite (only the last layer may be semi-infinite)");
    }
    // n_below matters only under a finite stack, but a NaN is rejected anywhere.
    ValidateIndex("n_below", n_below);
    // The depth of every interface must be finite: finite layers adding up to inf would make
    // the bottom unreachable without saying so.
    double depth = 0.0;
    for (std::size_t i = 0; i + 1 < layers.size() || (i < layers.size() && !IsSemiInfinite());
         ++i) {
        depth += layers[i].thickness;
        if (!std::isfinite(depth))
            RejectValue("layers[" + std::to_string(i) + "].thickness", layers[i].thickness,
                        "makes the depth of the stack overflow to inf");
    }
}

double LayerStack::TopOf(int layer) const {
    double z = 0.0;
    for (int i = 0; i < layer; ++i) z += layers[static_cast<std::size_t>(i)].thickness;
    return z;
}

double LayerStack::Thickness() const {
    return TopOf(static_cast<int>(layers.size()));
}

bool LayerStack::IsSemiInfinite() const {
    return !layers.empty() && std::isinf(layers.back().thickness);
}

LayerStack FromOpticalParams(const OpticalParams& params) {
    params.Validate();
    LayerStack stack;
    stack.n_above = 1.0;
    stack.n_below = params.eta / params.EtaBelow();  // eta_below = n_medium / n_below
    Layer layer;
    static_cast<Medium&>(layer) = params.Coefficients(stack.n_above);  // n = eta
    layer.thickness = params.thickness;
    stack.layers.push_back(layer);
    stack.Validate();
    return stack;
}

}  // namespace sssval::mc
