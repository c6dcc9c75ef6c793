#pragma once
// The geometry interface of the transport kernel (transport.h).
//
// The kernel knows nothing about planes: it only asks a geometry, for a ray starting inside a
// region (or outside, to enter), how far it is to the next interface and what is found there.
// The plane-parallel layers (layer_geometry.h) implement it; a triangle-mesh geometry (Embree)
// can implement the same members.
//
// Regions: an index >= 0 is a medium region (a layer); a negative index is an outside port,
// where a photon leaves the medium for good and is tallied as reflected (kOutsideTop) or
// transmitted (kOutsideBottom).

#include <concepts>
#include <type_traits>

#include "core/medium.h"
#include "core/vec3.h"

namespace sssval::mc {

inline constexpr int kOutsideTop = -1;     ///< the side the light comes from (reflectance)
inline constexpr int kOutsideBottom = -2;  ///< the far side (transmittance)

/// One region's medium as the kernel reads it in its hot loop: a Medium (core/medium.h) with
/// the derived quantities the kernel needs precomputed (Medium's own, computed once per region
/// instead of once per step).
struct KernelMedium {
    double sigma_a = 0.0;      ///< mm^-1
    double sigma_s = 0.0;      ///< mm^-1
    double sigma_t = 0.0;      ///< sigma_a + sigma_s (mm^-1)
    double inv_sigma_t = 0.0;  ///< 1 / sigma_t (mm), kInfinity when sigma_t = 0 (a clear region)
    double albedo = 0.0;       ///< sigma_s / sigma_t (0 when sigma_t = 0)
    double g = 0.0;            ///< Henyey-Greenstein mean cosine
    double n = 1.0;            ///< absolute refractive index

    KernelMedium() = default;
    /// \brief The kernel's form of `medium` (not validated: it was, where it was read).
    explicit KernelMedium(const Medium& medium)
        : sigma_a(medium.sigma_a),
          sigma_s(medium.sigma_s),
          sigma_t(medium.SigmaT()),
          inv_sigma_t(medium.InvSigmaT()),
          albedo(medium.Albedo()),
          g(medium.g),
          n(medium.n) {}
    /// The Medium it was built from.
    Medium Coefficients() const { return Medium{sigma_a, sigma_s, g, n}; }
};

/// The interface a ray reaches first.
struct Interface {
    double distance;  ///< along the ray from its origin (mm), >= 0; kInfinity when none
    Vec3 normal;      ///< unit normal pointing into the region beyond: Dot(direction, normal) > 0
    double n_here;    ///< absolute index on the ray's side
    double n_beyond;  ///< absolute index beyond
    int beyond;       ///< region beyond, or kOutsideTop / kOutsideBottom
};

/// What the transport kernel needs from a geometry.
template <class G>
concept Geometry = requires(const G& geometry, const Vec3& origin, const Vec3& direction,
                            int region) {
    /// The first interface along the ray (origin, unit direction) leaving `region`; for an
    /// outside region, the surface where the ray enters the medium.
    { geometry.NextInterface(origin, direction, region) } -> std::same_as<Interface>;
    /// The same, but free to answer distance = kInfinity when the interface lies beyond
    /// max_distance (the free path to the next collision): the common case costs less.
    { geometry.NextInterfaceWithin(origin, direction, region, 1.0) } -> std::same_as<Interface>;
    /// The medium of a region >= 0.
    { geometry.MediumOf(region) } -> std::same_as<const KernelMedium&>;
    /// Number of medium regions (absorption is tallied per region).
    { geometry.Regions() } -> std::same_as<int>;
};

/// Per-photon geometry state (optional). A geometry may keep what it learnt on a photon's
/// earlier steps (the mesh geometry: a lower bound on the photon's distance to the surface,
/// scene/mesh_geometry.h) in a type G::PhotonState, default-constructed for each photon as it
/// enters, and answer through an overload NextInterfaceWithin(origin, direction, region,
/// max_distance, PhotonState&). Its answer must be the stateless member's; the state it leaves
/// must describe the photon after the step as the kernel moves it: to the collision at
/// max_distance when no interface is returned, onto the interface otherwise. A geometry
/// without one (the layers) gets NoPhotonState, an empty type the kernel never touches, so its
/// code is what it was.
struct NoPhotonState {};

template <class G>
struct PhotonStateOf {
    using type = NoPhotonState;
};
template <class G>
requires requires {
    typename G::PhotonState;
}
struct PhotonStateOf<G> {
    using type = typename G::PhotonState;
};

/// \brief The kernel's step query: NextInterfaceWithin with the photon's state when the
/// geometry keeps one, without it otherwise.
template <Geometry G>
Interface NextInterfaceOnPath(const G& geometry, const Vec3& origin, const Vec3& direction,
                              int region, double max_distance,
                              typename PhotonStateOf<G>::type& state) {
    if constexpr (std::is_same_v<typename PhotonStateOf<G>::type, NoPhotonState>) {
        static_cast<void>(state);
        return geometry.NextInterfaceWithin(origin, direction, region, max_distance);
    } else {
        return geometry.NextInterfaceWithin(origin, direction, region, max_distance, state);
    }
}

}  // namespace sssval::mc
