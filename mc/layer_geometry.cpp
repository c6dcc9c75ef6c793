#include "mc/layer_geometry.h"

#include <cstddef>

namespace sssval::mc {

LayerGeometry::LayerGeometry(const LayerStack& stack)
    : n_above_(stack.n_above), n_below_(stack.n_below) {
    const int count = static_cast<int>(stack.layers.size());
    double z = 0.0;
    for (int i = 0; i < count; ++i) {
        const Layer& layer = stack.layers[static_cast<std::size_t>(i)];
        media_.emplace_back(layer);  // a Layer is a Medium and its thickness
        top_.push_back(z);
        z += layer.thickness;  // kInfinity for a semi-infinite last layer
    }
    top_.push_back(z);
    for (int i = 0; i < count; ++i) {
        neighbor_n_.push_back(i == 0 ? n_above_ : media_[static_cast<std::size_t>(i - 1)].n);
        neighbor_.push_back(i == 0 ? kOutsideTop : i - 1);
        const bool last = i + 1 == count;
        neighbor_n_.push_back(last ? n_below_ : media_[static_cast<std::size_t>(i + 1)].n);
        neighbor_.push_back(last ? kOutsideBottom : i + 1);
    }
}

Interface LayerGeometry::Enter(double z, double dz, int region) const {
    // From above, a downward ray meets z = 0; from below, an upward ray meets the bottom.
    if (region == kOutsideTop && dz > 0.0) {
        const double distance = z < 0.0 ? -z / dz : 0.0;
        return {distance, {0.0, 0.0, 1.0}, n_above_, media_.front().n, 0};
    }
    const double bottom = top_.back();
    if (region == kOutsideBottom && dz < 0.0 && bottom < kInfinity) {
        const double distance = z > bottom ? (bottom - z) / dz : 0.0;
        return {distance, {0.0, 0.0, -1.0}, n_below_, media_.back().n, Regions() - 1};
    }
    return {kInfinity, {0.0, 0.0, 1.0}, 1.0, 1.0, region};
}

}  // namespace sssval::mc
