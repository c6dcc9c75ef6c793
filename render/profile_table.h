#pragma once
// The radial profiles Rd(r) of a translucent object at render time
// (docs/rendering.md#3-diffusion-pipeline, "Profiles in the renderer"): K profiles (layers x
// channels, and single scattering) evaluated
// together at one distance, either directly (each model's own code, every call) or from a
// table built once on one log-spaced grid shared by all K, so that the grid position of a
// distance is found once per evaluation for all of them.
//
// Table: G nodes r_j = r_min (r_max / r_min)^(j / (G - 1)), kNodesPerDecade per decade; per
// profile the values ln Rd(r_j) are interpolated in ln r by a monotone piecewise-cubic Hermite
// interpolant [Fritsch & Carlson 1980, SIAM J. Numer. Anal. 17(2) 238-246: secant slopes,
// harmonic-mean node slopes, zero at local extrema], so the table never overshoots between
// nodes and is exact at them. A profile with a value <= 0 at any node (a model that goes
// negative) is interpolated in Rd instead of ln Rd, with the same scheme.
// Measured interpolation error against direct evaluation (tests/render/test_profile_table.cpp,
// at the midpoints between nodes, r in [1e-3, 60] mfp, eta 1.3-1.5, albedo' 0.5-0.999, with
// kNodesPerDecade = 64): at most 8.4e-7 (dipole), 6.8e-7 (bd), 5.9e-6 (pbd), 1.2e-6 (burley),
// 1.5e-6 (exact single scattering), and 1.1e-6 for qd except at albedo' 0.5, where its finite
// sum of Gaussians bends the far tail: 3.2e-4.
//
// Range: below r_min a profile is held at its value at r_min (burley and single scattering grow
// like 1/r at 0; r_min is 1e-5 of the smallest mean free path), and beyond r_max (the object's
// bounding-box diagonal, which no pair of surface points exceeds) it is evaluated directly
// (only rounding gets there).
//
// The sample kernel. An illumination point stands for its area A = pi R^2, not for a point:
// summing Rd(d) A at the point's distance d weighs the nearest points by Rd at one radius,
// which for profiles peaked or singular at 0 (single scattering, burley, QD's near field) is a
// large quadrature error (measured on the flat box at 0.25 mfp spacing, point kernel: 61 % for
// single scattering, 9 % for qd, 3 % for pbd). So a point's weight is the mean of Rd over the
// disc of radius R centred on it,
//   K(d) = (1 / pi R^2) integral over the disc of Rd(|x|) dA
// (one radial integral, DiscMean), exact for any profile when the shading point's surroundings
// are flat and the samples tile it with discs. In table mode the integral is of the profile's
// table (its interpolation error, ~1e-6, is far below the kernel table's): the ~170 profile
// values each kernel node's quadrature takes cost table look-ups, not model evaluations
// (the classical multipole's slab R and T, a mode sum of Bessel functions near the source,
// took 122 s of kernel building for the backlit disc's two auto-thickness nodes before, 1 s now).
// For d >= 8 R the disc mean is Rd(d) (relative difference ~ R^2 laplacian(Rd) / (8 Rd),
// below 1e-3 there for R <= 0.2 mfp); below R / 100 it is held at its value at R / 100 (it
// changes like (d / R)^2). Table mode tabulates ln K on its own log grid [R / 100, 8 R]
// (kNodesPerDecade per decade, the same monotone cubic); direct mode integrates each time.
// R = 0 gives the point kernel K(d) = Rd(d). Table against direct
// (tests/render/test_profile_table.cpp, R = 0.25 mfp spacing): below 2e-4 relative for the
// dipole; for single scattering 4.2e-3 at d = R, where the disc's rim crosses the profile's
// 1/r peak (a kink in K the cubic rounds), and 7.6e-4 near 32 R. In a whole image the two
// modes agree to 1e-6 (docs/guide/rendering.md).

#include <cstdint>
#include <functional>
#include <vector>

#include "core/errors.h"

namespace sssval::render {

enum class ProfileEval { kDirect, kTable };

/// \brief "direct" / "table".
const char* ToString(ProfileEval eval);

inline constexpr int kNodesPerDecade = 64;
/// The disc-mean kernel's range in units of the sample radius R (see above).
inline constexpr double kKernelInner = 0.01;
inline constexpr double kKernelOuter = 32.0;

class ProfileSet {
  public:
    using Function = std::function<double(double r)>;  ///< Rd (mm^-2) at r (mm) > 0

    /// \param r_min, r_max the range (mm), 0 < r_min < r_max
    /// \param sample_radius R = sqrt(A / pi) of one illumination point (mm), >= 0
    /// \param threads the table's values are computed on this many threads (0 = all cores;
    ///        core/parallel_loop.h): each node's value is its own, so the set is bitwise the
    ///        same for any count, and a failure names the same node (the profiles must then be
    ///        callable from several threads at once, as the renderer's direct mode needs too)
    /// \throw BadInput for a bad range, or a profile value that is not finite
    ProfileSet(std::vector<Function> profiles, double r_min, double r_max, ProfileEval eval,
               double sample_radius = 0.0, int threads = 1);

    std::size_t Size() const { return direct_.size(); }
    ProfileEval Eval() const { return eval_; }

    /// \brief out[k] = Rd_k(r) for every profile k (out has Size() elements).
    void Evaluate(double r, double* out) const;

    /// \brief out[k] = K_k(d), the sample kernel above (out has Size() elements).
    void Kernel(double d, double* out) const;

    /// \brief out[k] = int_0^rho K_k(r) w(r) 2 pi r dr, w = (1 - r^2 / rho^2)^2 (the windowed
    ///        mass of the near field, subsurface_exitance.h; K the sample kernel, smooth), by
    ///        Gauss-Kronrod 15 on 8 pieces (computed on each call: the caller keeps it).
    void Mass(double rho, double* out) const;

    /// \brief Nodes of the shared grid (0 in direct mode).
    std::size_t GridNodes() const { return log_r_.size(); }

  private:
    std::vector<Function> direct_;
    ProfileEval eval_;
    double r_min_, r_max_;
    double log_r_min_ = 0.0, inv_step_ = 0.0, step_ = 0.0;
    std::vector<double> log_r_;
    // Per profile: values y_j and Hermite slopes m_j in ln r (k * G + j).
    std::vector<double> y_, m_;
    std::vector<char> logarithmic_;
    double sample_radius_ = 0.0;
    // ln K on [R / 100, 8 R] and its slopes, per profile (k * kernel_nodes_ + j).
    double kernel_lo_ = 0.0, kernel_step_ = 0.0;
    std::size_t kernel_nodes_ = 0;
    std::vector<double> ky_, km_;
    double DiscMean(std::size_t k, double d) const;
    /// Profile k at r as Evaluate gives it (the table in table mode).
    double One(std::size_t k, double r) const;
    std::vector<double> at_r_min_;
};

}  // namespace sssval::render
