#pragma once
// Plane-parallel layers (MCML's geometry [Wang1995]) behind the generic Geometry interface:
// layer i occupies top[i] <= z < top[i + 1], the medium above z < 0 is kOutsideTop, the one
// below the last layer kOutsideBottom (absent when the last layer is semi-infinite).
//
// Region membership is carried by the photon, not inferred from its position, so a position
// rounded a hair past a plane cannot make the photon find the plane it has just left.

#include <vector>

#include "mc/geometry.h"
#include "mc/layer_stack.h"

namespace sssval::mc {

class LayerGeometry {
  public:
    /// \brief Geometry of a validated stack.
    explicit LayerGeometry(const LayerStack& stack);

    Interface NextInterface(const Vec3& origin, const Vec3& direction, int region) const {
        if (region < 0) return Enter(origin.z, direction.z, region);
        // Branch-free on the direction: side 1 is the plane below (dz > 0), 0 the one above.
        const double dz = direction.z;
        const int side = dz > 0.0 ? 1 : 0;
        const int k = 2 * region + side;
        double distance = (top_[region + side] - origin.z) / dz;  // +inf below a half-space
        distance = distance > 0.0 ? distance : 0.0;  // a position rounded past its plane
        if (dz == 0.0) distance = kInfinity;         // parallel to the planes
        return {distance,
                {0.0, 0.0, side ? 1.0 : -1.0},
                media_[region].n,
                neighbor_n_[k],
                neighbor_[k]};
    }

    /// \brief As NextInterface, but may return {kInfinity, ...} whenever the interface is
    /// farther than max_distance (the kernel only needs it when it is nearer).
    Interface NextInterfaceWithin(const Vec3& origin, const Vec3& direction, int region,
                                  double max_distance) const {
        if (region >= 0 && max_distance < kInfinity) {
            // Inside the layer at the end of the free path: no division, no interface.
            const double z = origin.z + max_distance * direction.z;
            if (z > top_[region] && z < top_[region + 1])
                return {kInfinity, {0.0, 0.0, 1.0}, media_[region].n, media_[region].n, region};
        }
        return NextInterface(origin, direction, region);
    }

    const KernelMedium& MediumOf(int region) const { return media_[region]; }
    int Regions() const { return static_cast<int>(media_.size()); }

  private:
    // By value: a reference to the kernel's position would force it out of registers.
    Interface Enter(double z, double dz, int region) const;

    std::vector<KernelMedium> media_;
    std::vector<double> top_;         ///< top_[i] = z of the top of layer i; top_[L] = bottom
    std::vector<double> neighbor_n_;  ///< [2i] index above layer i, [2i + 1] below it
    std::vector<int> neighbor_;       ///< [2i] region above layer i, [2i + 1] below it
    double n_above_ = 1.0, n_below_ = 1.0;
};

static_assert(Geometry<LayerGeometry>);

}  // namespace sssval::mc
