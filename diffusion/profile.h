#pragma once
// The one model interface (issue 2, item 9): evaluate any analytic profile by name for Rd(r),
// T(r) where defined, and the totals; every value carries validity flags.
//
// Each model lives in its own file (diffusion/<model>.{h,cpp}) as a value type plus free
// functions in double precision; this interface only wraps them for the CLI and the reports.

#include <functional>
#include <list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/errors.h"
#include "core/fresnel.h"
#include "core/optical_params.h"

namespace sssval {

/// Why a value may not be trusted; bit flags, 0 = valid. A flagged value is still finite.
enum ValidityFlag : unsigned {
    kValid = 0,
    kNotDefined = 1u << 0,           ///< the model does not provide this quantity (value 0)
    kOutsideDomain = 1u << 1,        ///< e.g. classical multipole with d < 1 mfp gives T < 0
    kNotConverged = 1u << 2,         ///< a series or quadrature missed its tolerance
    kNearFieldUnreliable = 1u << 3,  ///< e.g. QD for r < 2 sqrt(nu_0)
    kSemiInfiniteOnly = 1u << 4,     ///< a semi-infinite model evaluated for a finite slab
    kFitOutOfRange = 1u << 5,        ///< Fresnel-moment fits used outside eta in [0.5, 2]
    kNoSolution = 1u << 6,           ///< an inversion has no solution
    kOutsideTable = 1u << 7,         ///< beyond a table's radii: value 0, never extrapolated
    kTruncatedTotal = 1u << 8,       ///< a total integrated over a table's radii only
};

/// \brief Throws BadInput unless theta_i (radians) is in [0, pi/2).
void CheckIncidence(double theta_i);

/// \brief Comma-separated names of the set flags ("ok" when none), for CSV and reports.
std::string DescribeFlags(unsigned flags);
/// \brief The flags of DescribeFlags' text with `separator` between names; nullopt for a name
///        it does not know.
std::optional<unsigned> FlagsFromNames(std::string_view names, char separator = ',');

struct Evaluation {
    double value = 0.0;
    unsigned flags = kValid;
};

/// Which part of the reflected light a model describes; compare pairs it with the MC tally.
enum class LightPart { kMultiple, kSingle, kTotal };
const char* ToString(LightPart part);

/// Time schedule of quantized diffusion (docs/formulas.md#51-time-quantization).
enum class QdSchedule {
    kComplete,    ///< recommended: tau from nu_min up to sigma_a tau >= 50 (or a nu_max bound)
    kThesisPeak,  ///< the thesis's ch. 5: nu_peak = 2 D_G / sigma_a as the LARGEST variance
};

/// Numerical options shared by all models; defaults give converged validation values.
struct ModelOptions {
    MomentMethod moments = MomentMethod::Exact;
    double qd_ratio = 1.6180339887498949;  ///< QD geometric ratio s > 1 (golden ratio)
    QdSchedule qd_schedule = QdSchedule::kComplete;
    double qd_nu_min = 0.0;  ///< smallest Gaussian variance (mm^2); 0 = 1e-4 / sigma_t'^2
    int poles = -1;          ///< image pairs for slabs; -1 = automatic (1e-12 tail)
    int pbd_samples = 100;   ///< PBD deterministic depth samples (pbrt uses 100)
    bool pbd_kappa = true;   ///< apply the PBD kappa correction
    double quadrature_rel_tol = 1e-10;  ///< for exact references
};

/// A model prepared for one medium (precomputation done at construction).
class Profile {
  public:
    virtual ~Profile() = default;
    /// Diffuse reflectance Rd(r) (mm^-2) at radius r >= 0 (mm) for normal pencil incidence.
    virtual Evaluation Reflectance(double r) const = 0;
    /// Transmittance T(r) (mm^-2) at the bottom face of a slab; kNotDefined by default.
    virtual Evaluation Transmittance(double r) const;
    /// \brief Rd(x, y) (mm^-2) per unit power that entered, for a pencil beam at incidence
    ///        theta_i (radians in the medium above, [0, pi/2)) hitting the origin of the
    ///        surface and travelling towards +x (the MC's convention, mc/source.h). The
    ///        default is a radial model's answer, Reflectance(sqrt(x^2 + y^2)): the profile
    ///        at the distance, as renderers use it; a model with a direction dependence
    ///        (dirpole) overrides it.
    /// \throws BadInput for theta_i outside [0, pi/2) (NaN included)
    virtual Evaluation ReflectanceAt(double x, double y, double theta_i) const;
    /// \brief True when ReflectanceAt depends on theta_i and on the direction of (x, y).
    virtual bool DependsOnIncidence() const { return false; }
    /// Total Rd = int Rd(r) 2 pi r dr (closed form where one exists).
    virtual Evaluation TotalReflectance() const = 0;
    /// Total T; kNotDefined by default.
    virtual Evaluation TotalTransmittance() const;

    /// \brief Rd at every radius of r into out (out.size() == r.size()): one call for a whole
    ///        array, which a model evaluated outside C++ (a Python function) needs to be
    ///        fast. The default calls Reflectance once per radius.
    virtual void Reflectances(std::span<const double> r, std::span<Evaluation> out) const;
    /// \brief T at every radius of r into out; the default calls Transmittance.
    virtual void Transmittances(std::span<const double> r, std::span<Evaluation> out) const;
};

/// Prepares a model for one medium; throws BadInput (or an InputError naming a
/// file and key) when the model rejects the medium.
using ProfileFactory =
    std::function<std::unique_ptr<Profile>(const OpticalParams&, const ModelOptions&)>;

struct ModelInfo {
    std::string name;   ///< CLI name, e.g. "dipole"
    std::string title;  ///< e.g. "classical dipole [Jensen2001]"
    LightPart part;
    bool handles_slab;  ///< finite thickness modelled (else kSemiInfiniteOnly for slabs)
    ProfileFactory make;
    /// Where a model from outside the library came from ("table FILE", "plugin LIB",
    /// "python"); empty for the built-in models.
    std::string origin = {};
    /// What identifies a user model's values in a cache key (a SHA-256 of its table or
    /// plugin file); empty for the built-in models, whose code is in the keys already.
    std::string content_key = {};
    /// False when nothing identifies the model's values (a Python function): results that
    /// use it are never cached.
    bool cacheable = true;

    bool IsBuiltIn() const { return origin.empty(); }
};

/// \brief All models in the order reports list them: the built-in ones, then the models
///        registered with RegisterModel in the order they were registered. The references
///        stay valid until that model is unregistered.
const std::list<ModelInfo>& AllModels();
/// \brief The model with this CLI name, or nullptr.
const ModelInfo* FindModel(std::string_view name);
/// \brief Prepares a model by name; throws BadInput for an unknown name or
///        invalid parameters (the message names them).
std::unique_ptr<Profile> MakeProfile(std::string_view name, const OpticalParams& params,
                                     const ModelOptions& options = {});
/// \brief Prepares a model already resolved (ResolveModelList, FindModel); throws BadInput
///        for invalid parameters.
std::unique_ptr<Profile> MakeProfile(const ModelInfo& model, const OpticalParams& params,
                                     const ModelOptions& options = {});

/// \brief Adds a model from outside the library (a table, a plugin, a Python function) to
///        AllModels(), after the built-in ones; every subcommand then takes it by name.
///        Registration is not thread-safe: register before evaluating.
/// \param replace when true a user model of the same name is replaced in place (Python
///        sessions redefine functions); a built-in name is never replaced. Registering the
///        same model again (same name, origin and content key) does nothing.
/// \throws BadInput for a bad name (CheckModelName) or a name taken
void RegisterModel(ModelInfo info, bool replace = false);
/// \brief Removes a registered user model; false when there is none of that name.
bool UnregisterModel(std::string_view name);
/// \brief A user model's name must be usable as a report row and a CSV column: letters,
///        digits, '_', '-' and '.', starting with a letter, at most 64 characters, and not
///        "all" or "auto" (the pairing suffixes "+ss" and "@total" cannot occur then).
/// \throws BadInput saying what is wrong with the name
void CheckModelName(std::string_view name);

}  // namespace sssval
