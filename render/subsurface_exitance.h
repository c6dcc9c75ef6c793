#pragma once
// The subsurface light of one translucent object for the diffusion pipeline
// (docs/rendering.md#3-diffusion-pipeline): its illumination map, the irradiance octree over it,
// and the radial profiles of its S(wi)SS layers, prepared once; then the multiply scattered
// exitance at any surface point
//   M(x_o) = sum_i Rd(|x_o - x_i|) E_t(x_i) A_i          (per layer, channel, front/back tag)
// with Rd(d) A_i the mean of Rd over an annulus of area A_i at d (the sample kernel K of
// profile_table.h: each point stands for its area, so singular near fields integrate right),
// by one octree traversal (irradiance_octree.h), and the single-scattering exitance of the top
// layer the same way from the exact first-order radial profile, always tabulated
// (profile_table.h; RdSingleScatteringExact per evaluation would cost an adaptive quadrature).
//
// Near-field renormalisation: the points within rho = kNearFieldRadii R of x_o (R = sqrt(A_i /
// pi)) carry most of a peaked profile's weight (single scattering: ~40 % within R at 0.25 mfp),
// and how many of them fall how close is an accident of the point set (measured on the flat box
// without it: single scattering +-35 %, qd +-5 %). So each point's weight K A is split by the
// smooth window w(d) = (1 - d^2 / rho^2)^2 (d < rho): (1 - w) K A stays as it is, and the
// windowed parts are rescaled together to the exact windowed mass of the profile,
//   W = int_0^rho w(r) K(r) 2 pi r dr:   contribution  W (sum w K A E_t) / (sum w K A)
// (K, not Rd: the sum of w K A estimates the integral of w K).
// This assumes the surface within rho (a fraction of a mean free path) is smooth and flat; on a
// closed mesh an edge within rho still has area on both sides. The smooth window keeps a point
// crossing rho from changing the result by a step. Without a point within rho the sum is left
// as it is.
//
// Rd(r) is the library's radiant exitance per unit power entering the medium, already through
// the exit boundary, so E_t (not E) multiplies it. A layer whose model describes the total
// reflected light (burley, LightPart::kTotal) already holds single scattering: the top layer's
// single term is then off.
//
// A layer with a thickness t (a slab, Donner & Jensen 2005; the model's own slab form:
// multipole, qd, ext) takes its slab reflectance R(r) for the front-lit points (as above) and
// its transmittance T(r) for the back-lit ones, at the lateral distance r = sqrt(d^2 - t^2)
// (0 for d < t): the object is taken to be locally a slab of thickness t whose far face holds
// the back-lit points (a thin object lit from behind). T takes the same disc-mean kernel and
// near-field renormalisation as R, in r (a slab's T is peaked at r = 0 when its sources lie
// near the far face: the classical multipole at t ~ 1 mfp; the point kernel was off by 2x there).
// The top layer's single scattering stays the semi-infinite first-order profile at the distance
// d (>= t for the back-lit points).
// A layer with auto_thickness (docs/rendering.md#auto-thickness) is such a slab at the shading
// points thinner than its grid's largest thickness (slab_profile_grid.h: kAutoThicknessMfp
// transport mean free paths), with the thickness measured at x_o and R, T, their masses
// interpolated between the grid's neighbouring thicknesses; elsewhere it is semi-infinite.
// Profile flags (kNearFieldUnreliable, ...) are not acted on: the render uses the values.
//
// A directional layer (model dirpole, docs/rendering.md#directional-layers-dirpole) is not
// radial: each point's (or far cluster's) value is the model's own S_d(x_i, w_12; x_o) as an
// exitance, Rd = pi (1 - 2 C1(1/eta)) S_d (docs/formulas.md#19-directional-dipole, eq. 19.8),
// evaluated directly with the entry point, its normal and the per-channel mean refracted
// direction of the illumination map (illumination_map.h, irradiance_octree.h) and the exit
// point's normal, times the disc-mean correction of its normal-incidence reduction Rd_0(r),
// K_0(d) / Rd_0(d) (1 beyond 32 R, where the kernel is the profile). Its near-field weights and
// windowed mass are those of K_0, the radial table of Rd_0 the layer keeps for them: under one
// light at normal incidence on a plane the layer renders exactly as its reduction Rd_0 would.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/errors.h"
#include "diffusion/dirpole.h"
#include "render/illumination_cache.h"
#include "render/illumination_map.h"
#include "render/irradiance_octree.h"
#include "render/profile_table.h"
#include "render/slab_profile_grid.h"
#include "render/swiss_material.h"

namespace sssval::render {

/// \brief Exit lobe of docs/rendering.md#3-diffusion-pipeline: radiance per unit exitance,
///        (1 - F_r(cos theta_o; 1/eta)) / (pi (1 - F_dr,ext(eta))), F_dr,ext = 2 C1(1/eta).
double ExitantRadianceFactor(double cos_o, double eta);

/// Exitance (W mm^-2) at a point, per channel.
struct Exitance {
    std::array<std::array<double, 3>, kSssLayers> front{}, back{};  ///< per layer
    std::array<double, 3> single_front{}, single_back{};            ///< top layer's profile
    std::uint64_t nodes_visited = 0;
    std::uint64_t profile_evaluations = 0;
    /// Directional (dirpole) values evaluated, per channel, and how many the model clamped at 0
    std::uint64_t directional_evaluations = 0, directional_clamped = 0;
};

/// The near-field radius rho in sample radii R (see above).
inline constexpr double kNearFieldRadii = 4.0;

struct SubsurfaceOptions {
    double spacing_mfp = 0.25;  ///< illumination-map spacing in mean free paths of the top layer
    int irradiance_samples = 64;
    ProfileEval eval = ProfileEval::kTable;
    std::uint64_t seed = 1;
    int threads = 0;
};

/// \brief The illumination-map options of material's object: spacing_mfp times the smallest
///        mean free path 1 / sigma_t' of the top layer's channels (of every active layer's when
///        the top one is off), and the options' samples, seed and threads. SubsurfaceExitance
///        builds (or takes from the cache) its map with these, and so can a caller that needs
///        the map before it renders (cli/swiss_auto.h): the map depends on the layers'
///        coefficients, not on their models.
IlluminationMapOptions MaterialMapOptions(const SwissMaterial& material,
                                          const SubsurfaceOptions& options);

class SubsurfaceExitance {
  public:
    /// \param maps the illumination maps shared with other renders of the scene
    ///        (illumination_cache.h), or nullptr to build this object's own
    /// \throw BadInput naming the layer and the problem (unknown model, bad
    ///        coefficients, no layer on), or the spacing
    SubsurfaceExitance(const RenderScene& scene, int object, const SwissMaterial& material,
                       const SubsurfaceOptions& options, IlluminationCache* maps = nullptr);

    /// \brief The exitance at x_o of outward unit normal n_o (which the directional layers need).
    /// \param thickness the object's local thickness at x_o (mm, scene/local_thickness.h), for
    ///        the layers with auto_thickness; kInfinity (or any thickness >= the grid's
    ///        largest): the semi-infinite profiles, exactly as without auto
    Exitance At(const Vec3& x_o, const Vec3& n_o, double epsilon,
                double thickness = kInfinity) const;
    /// \brief The same without the exit normal, for materials without a directional layer.
    /// \throw std::logic_error when a layer is directional (a caller's bug)
    Exitance At(const Vec3& x_o, double epsilon, double thickness = kInfinity) const;

    /// \brief Whether a layer is directional (dirpole).
    bool Directional() const;

    /// \brief Whether a layer has auto_thickness (the caller then measures the thickness).
    bool AutoThickness() const;
    /// \brief The auto-thickness slab tables built so far (slab_profile_grid.h: on first use).
    std::size_t SlabNodesBuilt() const;

    const IlluminationMap& Map() const { return lit_->map; }
    const IrradianceOctree& Tree() const { return lit_->tree; }
    const SwissMaterial& Material() const { return material_; }
    double SpacingMm() const { return spacing_mm_; }
    /// Whether the map came from the cache (then MapSeconds and TreeSeconds are 0: nothing
    /// was built).
    bool MapReused() const { return map_reused_; }
    double MapSeconds() const { return map_reused_ ? 0.0 : lit_->map_seconds; }
    double TreeSeconds() const { return map_reused_ ? 0.0 : lit_->tree_seconds; }
    double ProfileSeconds() const { return profile_seconds_; }
    /// CPU seconds of the process (every thread) in the map and octree stage and in the
    /// profile stage (core/cpu_time.h): the figures that a shared machine's load leaves alone.
    double MapCpuSeconds() const { return map_cpu_seconds_; }
    double ProfileCpuSeconds() const { return profile_cpu_seconds_; }

  private:
    Exitance Sum(const Vec3& x_o, const Vec3* n_o, double epsilon, double thickness) const;

    SwissMaterial material_;
    std::vector<int> active_;  ///< layers with weight != 0, in order
    bool single_ = false;
    double spacing_mm_ = 0.0;
    std::shared_ptr<const LitSurface> lit_;  ///< the map and its octree
    bool map_reused_ = false;
    // Shared within the process (profile_table_cache.h).
    std::shared_ptr<const ProfileSet> profiles_;  ///< active layer a, channel c at 3 a + c
    std::shared_ptr<const ProfileSet> single_profiles_;
    std::vector<double> thickness_;                            ///< per active layer (mm; inf: none)
    std::vector<std::shared_ptr<const ProfileSet>> transmit_;  ///< per active layer: T (slabs)
    std::vector<std::array<double, 3>> transmit_mass_;         ///< W of each T (slabs only)
    /// Per active layer: the slab tables over thickness (auto_thickness only, else null).
    std::vector<std::unique_ptr<SlabProfileGrid>> grids_;
    /// Per active layer: its dirpole coefficients per channel (directional layers only; a
    /// channel whose medium does not scatter, alpha' = 0, reflects nothing: scatters false).
    struct DirectionalLayer {
        bool on = false;
        std::array<DirpoleCoeffs, 3> coeffs{};
        std::array<bool, 3> scatters{};
    };
    std::vector<DirectionalLayer> directional_;
    double sample_radius_ = 0.0;                        ///< R (mm)
    double near_radius_ = 0.0;                          ///< rho (mm); 0 = no renormalisation
    std::vector<double> near_mass_, single_near_mass_;  ///< W per profile
    double profile_seconds_ = 0.0, map_cpu_seconds_ = 0.0, profile_cpu_seconds_ = 0.0;
};

}  // namespace sssval::render
