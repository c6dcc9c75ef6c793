#pragma once
// Which Monte Carlo tally each model is compared against (issue 4, section 1: single scattering
// handled explicitly).
//
// The MC splits the reflected light by scattering order: exactly one scattering event
// ("single") and two or more ("multiple"). Diffusion models are derived for multiple
// scattering, so each report row pairs a model (or a sum of models) with one part:
//   - a multiple-scattering model M (dipole, bd, qd, multipole, pbd, ext):
//       "M"        vs the MC multiply-scattered light;
//       "M+ss"     M plus the exact single-scattering term (ss-exact: the quadrature the MC's
//                  single tally is tested against) vs the MC total;
//       "M@total"  M alone vs the MC total: how the thesis used the classical dipole
//                  ("dipole@total"), and the same for the others. A diffusion model's
//                  first-collision source also sends out light that scatters only once, so
//                  which pairing fits best is an empirical question the report answers;
//   - a total-light model (burley): vs the MC total;
//   - a single-scattering term (ss, pbrt's 100-sample estimator; ss-exact, the exact
//     quadrature): vs the MC singly-scattered light.
// Every row states its pairing in the report.
//
// Slabs: T(r) is compared for the rows of one model alone, against the same part of the MC
// transmittance; "M+ss" rows have none, since the library has no single-scattering
// transmittance model (ss defines no T).

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "diffusion/profile.h"

namespace sssval {

/// The part of the reflected light a row is compared against.
enum class McTally { kTotal, kMultiple, kSingle };

/// \brief "total", "multiple" or "single".
const char* ToString(McTally tally);

/// One report row: models summed, and the MC tally they are compared against.
struct Pairing {
    std::string id;  ///< CSV-safe row name, e.g. "bd", "bd+ss", "dipole@total"
    std::vector<const ModelInfo*> models;  ///< registry models, summed
    McTally tally = McTally::kTotal;
    std::string description;  ///< one line for the report
};

/// \brief The single-scattering model the "M+ss" rows add: the exact quadrature. It costs
///        ~20x pbrt's estimator per R(r) (bench/bench_profiles, docs/guide/speed.md), which the
///        reports afford; the row keeps the name "M+ss" so gate specs and tables stay comparable.
inline constexpr const char* kSingleScatteringModel = "ss-exact";
/// \brief The suffix of the "M+ss" row ids.
inline constexpr const char* kSingleScatteringSuffix = "+ss";

/// \brief The rows for the given models, in the order given (rules in the file comment).
/// \param models resolved once from what the user named (resolve/model_request.h)
std::vector<Pairing> MakePairings(std::span<const ModelInfo* const> models);

/// \brief Every registry model, in report order.
std::vector<const ModelInfo*> AllModelInfos();
/// \brief Every registry name, in report order.
std::vector<std::string> AllModelNames();
/// \brief The names of models ("bd", "ss-exact").
std::vector<std::string> ModelNames(std::span<const ModelInfo* const> models);
/// \brief The names of models joined by '+' ("bd+ss-exact"), as reports write a row's models.
std::string JoinModelNames(std::span<const ModelInfo* const> models);

/// The models of one row prepared for one medium, evaluated as their sum.
class CombinedProfile {
  public:
    /// \throws BadInput when a model rejects the medium (the message names it)
    CombinedProfile(const Pairing& pairing, const OpticalParams& params,
                    const ModelOptions& options);

    /// Sums of the models' values (mm^-2 and dimensionless) with the OR of their flags; a
    /// model that does not define a quantity adds nothing, and the sum is kNotDefined only
    /// when no model defines it. For a slab, a model that treats only semi-infinite media
    /// (ModelInfo::handles_slab false) adds kSemiInfiniteOnly.
    Evaluation Reflectance(double r) const;
    Evaluation Transmittance(double r) const;
    Evaluation TotalReflectance() const;
    Evaluation TotalTransmittance() const;

  private:
    template <typename Get>
    Evaluation Sum(const Get& get) const;
    std::vector<std::unique_ptr<Profile>> profiles_;
    std::vector<unsigned> extra_flags_;  ///< per profile: kSemiInfiniteOnly or 0
};

}  // namespace sssval
