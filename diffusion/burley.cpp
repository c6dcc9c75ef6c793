// Christensen-Burley normalized diffusion [ChristensenBurley2015].
#include "diffusion/burley.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/format.h"
#include "diffusion/better_dipole.h"
#include "diffusion/point_source.h"
#include "diffusion/reference_total.h"

namespace sssval {

double BurleySearchlightScale(double albedo) {
    const double offset = std::abs(albedo - 0.8);
    return 1.85 - albedo + 7.0 * offset * offset * offset;
}

double BurleyDiffuseTransmissionScale(double albedo) {
    const double offset = albedo - 0.8;
    return 1.9 - albedo + 3.5 * offset * offset;
}

double BurleyDmfpScale(double albedo) {
    const double offset = albedo - 0.33;
    const double square = offset * offset;
    return 3.5 + 100.0 * square * square;
}

BurleyCoeffs DeriveBurley(double albedo, double mean_free_path) {
    if (!(albedo >= 0.0 && albedo <= 1.0)) RejectValue("albedo", albedo, "must be in [0, 1]");
    if (!(mean_free_path > 0.0 && std::isfinite(mean_free_path)))
        RejectValue("mean_free_path", mean_free_path, "must be finite and > 0 (mm)");
    BurleyCoeffs c;
    c.albedo = albedo;
    c.mean_free_path = mean_free_path;
    c.scale = BurleySearchlightScale(albedo);  // >= 0.906 on [0, 1]
    c.d = mean_free_path / c.scale;
    return c;
}

BurleyCoeffs DeriveBurley(const OpticalParams& params, BurleyAlbedo albedo, MomentMethod moments) {
    params.Validate();
    if (albedo == BurleyAlbedo::kReferenceTotal) {
        const Evaluation total = ReferenceTotalReflectance(params.AlbedoReduced(), params.eta);
        BurleyCoeffs c = DeriveBurley(total.value, params.MeanFreePath());
        c.flags = total.flags;
        return c;
    }
    OpticalParams half_space = params;
    half_space.thickness = kInfinity;  // the bottom face plays no part
    const GrosjeanCoeffs grosjean = DeriveGrosjean(half_space, moments);
    return DeriveBurley(RdBetterDipoleTotal(grosjean), params.MeanFreePath());
}

double RdBurley(double r, const BurleyCoeffs& c) {
    if (r == kInfinity) return 0.0;
    return c.albedo * (std::exp(-r / c.d) + std::exp(-r / (3.0 * c.d))) /
           (8.0 * std::numbers::pi * c.d * r);
}

double RdBurleyTotal(const BurleyCoeffs& c) {
    return c.albedo;
}

namespace {

class BurleyProfile final : public Profile {
  public:
    BurleyProfile(const OpticalParams& params, const ModelOptions& options, BurleyAlbedo albedo)
        : coeffs_(DeriveBurley(params, albedo, options.moments)),
          flags_(coeffs_.flags |
                 (albedo == BurleyAlbedo::kBetterDipoleTotal
                      ? BoundaryFlags(params.eta, options.moments)
                      : kValid) |
                 (params.IsSemiInfinite() ? kValid : kSemiInfiniteOnly)) {}

    Evaluation Reflectance(double r) const override {
        CheckRadius(r);
        if (r == 0.0) return {0.0, flags_ | kNotDefined};  // ~ 1/r: no finite value
        return {RdBurley(r, coeffs_), flags_};
    }
    Evaluation TotalReflectance() const override { return {RdBurleyTotal(coeffs_), flags_}; }

  private:
    BurleyCoeffs coeffs_;
    unsigned flags_;
};

}  // namespace

std::unique_ptr<Profile> MakeBurleyProfile(const OpticalParams& params,
                                           const ModelOptions& options) {
    return std::make_unique<BurleyProfile>(params, options, BurleyAlbedo::kReferenceTotal);
}

std::unique_ptr<Profile> MakeBurleyBetterDipoleProfile(const OpticalParams& params,
                                                       const ModelOptions& options) {
    return std::make_unique<BurleyProfile>(params, options, BurleyAlbedo::kBetterDipoleTotal);
}

}  // namespace sssval
