// sssval.profile / sssval.total: the analytic models of diffusion/profile.h evaluated over NumPy
// arrays, exactly as `sssval profile` evaluates them (cli/profile.cpp): the same medium
// (python/medium_keywords.h), the same MakeProfile and options, the same kSemiInfiniteOnly flag for
// a model that does not treat slabs, and the same messages for bad arguments.
//
// Broadcasting: r and every medium keyword may be arrays; they broadcast as NumPy does, and the
// result has the broadcast shape. A model is prepared once per run of equal consecutive media
// (so an array of radii over one medium prepares it once).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/materials.h"
#include "diffusion/profile.h"
#include "python/bindings.h"
#include "python/medium_keywords.h"
#include "resolve/model_request.h"
#include "resolve/value_text.h"

namespace sssval::python {
namespace {

using namespace pybind11::literals;

ModelOptions ResolveOptions(const std::string& moments) {
    ModelOptions options;
    options.moments = ResolveMomentMethod(moments);
    return options;
}

// The same check as `sssval profile`: a NaN or Inf from a model is a bug, not a value.
double CheckedValue(const Evaluation& e, const ModelInfo& model, const NamedMedium& medium,
                    const std::string& where) {
    if (!std::isfinite(e.value))
        throw std::runtime_error("model " + std::string(model.name) + " returned " +
                                 FormatNumber(e.value) + " for " + medium.label + " at " + where +
                                 " (a bug in the model)");
    return e.value;
}

// One model; r == nullopt: totals. Returns (values, flags).
py::tuple EvaluateModel(const ModelInfo& model, const std::optional<py::object>& r,
                        const std::vector<py::object>& keywords,
                        const std::optional<std::string>& material, bool transmittance,
                        const std::string& moments) {
    const ModelOptions options = ResolveOptions(moments);

    // Broadcast r and the given keywords together (NumPy's rules), as contiguous doubles.
    py::module_ np = py::module_::import("numpy");
    std::vector<size_t> slots;  // keyword index of each broadcast operand after r
    py::list operands;
    if (r) operands.append(np.attr("asarray")(*r, "dtype"_a = "float64"));
    // keywords: the numeric medium keywords (the ones that may be arrays), in the order of
    // kNumericMediumKeywords.
    for (size_t k = 0; k < kNumericMediumKeywords.size(); ++k) {
        if (keywords[k].is_none()) continue;
        slots.push_back(k);
        operands.append(np.attr("asarray")(keywords[k], "dtype"_a = "float64"));
    }
    std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> arrays;
    std::vector<py::ssize_t> shape;
    if (py::len(operands) > 0) {
        py::tuple broadcast = np.attr("broadcast_arrays")(*operands);
        // The shape before ascontiguousarray, which makes 0-d arrays 1-d.
        shape = py::cast<std::vector<py::ssize_t>>(broadcast[0].attr("shape"));
        for (const py::handle a : broadcast) arrays.emplace_back(np.attr("ascontiguousarray")(a));
    }
    py::array_t<double> values(shape);
    py::array_t<std::uint32_t> flags(shape);
    const py::ssize_t n = values.size();
    std::vector<const double*> in;
    for (const auto& a : arrays) in.push_back(a.data());
    double* out_values = values.mutable_data();
    std::uint32_t* out_flags = flags.mutable_data();

    {
        py::gil_scoped_release release;
        const size_t first_keyword = r ? 1 : 0;
        auto args_at = [&](py::ssize_t i) {
            MediumRequest args;
            args.material = material;
            for (size_t s = 0; s < slots.size(); ++s)
                args.*kNumericMediumKeywords[slots[s]].member = in[first_keyword + s][i];
            return args;
        };
        // Runs of equal consecutive media: one prepared model and one call for the run's
        // radii (a model evaluated outside C++, a Python function, is called once per run).
        for (py::ssize_t begin = 0; begin < n;) {
            const MediumRequest args = args_at(begin);
            py::ssize_t end = begin + 1;
            while (end < n && args_at(end) == args) ++end;
            const NamedMedium medium = ResolveSingleMedium(args);
            if (transmittance) CheckTransmittanceMedium(medium);
            const std::unique_ptr<Profile> profile = PrepareProfile(model, medium, options);
            std::vector<Evaluation> e(static_cast<size_t>(end - begin));
            std::vector<double> radii;
            if (r) {
                for (py::ssize_t i = begin; i < end; ++i) {
                    const double radius = in[0][i];
                    CheckProfileRadius("r", radius, FormatNumber(radius));
                    radii.push_back(radius);
                }
                if (transmittance)
                    profile->Transmittances(radii, e);
                else
                    profile->Reflectances(radii, e);
            } else {
                for (Evaluation& x : e)
                    x = transmittance ? profile->TotalTransmittance() : profile->TotalReflectance();
            }
            for (py::ssize_t i = begin; i < end; ++i) {
                Evaluation& x = e[static_cast<size_t>(i - begin)];
                // Models that do not treat slabs still answer for one, as a semi-infinite one.
                if (!model.handles_slab && !medium.params.IsSemiInfinite())
                    x.flags |= kSemiInfiniteOnly;
                const std::string where =
                    std::string(transmittance ? "T r = " : "r = ") +
                    (r ? FormatNumber(radii[static_cast<size_t>(i - begin)]) : "total");
                out_values[i] = CheckedValue(x, model, medium, where);
                out_flags[i] = x.flags;
            }
            begin = end;
        }
    }
    // A scalar in, a scalar out (as NumPy's ufuncs do).
    if (shape.empty()) return py::make_tuple(py::float_(out_values[0]), py::int_(out_flags[0]));
    return py::make_tuple(values, flags);
}

// One model name: (values, flags); a list or "all": {name: (values, flags)} in report order.
py::object Evaluate(const std::string& model_text, const std::optional<py::object>& r,
                    const std::vector<py::object>& keywords,
                    const std::optional<std::string>& material, bool transmittance,
                    const std::string& moments) {
    const std::vector<const ModelInfo*> models = ResolveModelList("model", model_text);
    if (model_text != "all" && model_text.find(',') == std::string::npos)
        return EvaluateModel(*models.front(), r, keywords, material, transmittance, moments);
    py::dict out;
    for (const ModelInfo* model : models)
        out[py::str(std::string(model->name))] =
            EvaluateModel(*model, r, keywords, material, transmittance, moments);
    return out;
}

std::vector<py::object> Keywords(const py::object& mua, const py::object& mus,
                                 const py::object& sigma_s_prime, const py::object& g,
                                 const py::object& eta, const py::object& thickness,
                                 const py::object& eta_below) {
    return {mua, mus, sigma_s_prime, g, eta, thickness, eta_below};
}

constexpr const char* kMediumDoc =
    "model: a name (see models()), or a comma-separated list or 'all' for a dict name -> "
    "(values, flags). Medium keywords (each a number or an array; they broadcast with r): mua "
    "(sigma_a, "
    "mm^-1), mus (sigma_s, mm^-1) or sigma_s_prime (reduced, mm^-1), g (default 0), eta "
    "(n_medium / n_outside, default 1 or the material's), thickness (mm; None or inf: "
    "semi-infinite), eta_below (bottom face of a slab); material 'NAME:C' (a Jensen 2001 "
    "preset, one channel) instead of mua and mus. moments: 'exact' or 'fit' (Fresnel "
    "moments). Returns (values, flags): float64 and uint32 arrays of the broadcast shape; a "
    "value whose flags include NOT_DEFINED is 0 (the model does not provide it; the CLI "
    "leaves that cell empty). Bad arguments raise ValueError with the CLI's message.";

}  // namespace

void BindProfiles(py::module_& m) {
    m.def(
        "profile",
        [](const std::string& model, const py::object& r, const py::object& mua,
           const py::object& mus, const py::object& g, const py::object& eta,
           const py::object& thickness, bool transmittance, const std::string& moments,
           const py::object& sigma_s_prime, const py::object& eta_below,
           const std::optional<std::string>& material) {
            return Evaluate(model, r,
                            Keywords(mua, mus, sigma_s_prime, g, eta, thickness, eta_below),
                            material, transmittance, moments);
        },
        "model"_a, "r"_a, py::kw_only(), "mua"_a = py::none(), "mus"_a = py::none(),
        "g"_a = py::none(), "eta"_a = py::none(), "thickness"_a = py::none(),
        "transmittance"_a = false, "moments"_a = "exact", "sigma_s_prime"_a = py::none(),
        "eta_below"_a = py::none(), "material"_a = py::none(),
        (std::string("Rd(r) (mm^-2) of an analytic model at radii r (mm) for a normally "
                     "incident pencil beam, as `sssval profile --model MODEL --r ...`; with "
                     "transmittance=True T(r) at the bottom of a slab instead. ") +
         kMediumDoc)
            .c_str());
    m.def(
        "total",
        [](const std::string& model, const py::object& mua, const py::object& mus,
           const py::object& g, const py::object& eta, const py::object& thickness,
           bool transmittance, const std::string& moments, const py::object& sigma_s_prime,
           const py::object& eta_below, const std::optional<std::string>& material) {
            return Evaluate(model, std::nullopt,
                            Keywords(mua, mus, sigma_s_prime, g, eta, thickness, eta_below),
                            material, transmittance, moments);
        },
        "model"_a, py::kw_only(), "mua"_a = py::none(), "mus"_a = py::none(), "g"_a = py::none(),
        "eta"_a = py::none(), "thickness"_a = py::none(), "transmittance"_a = false,
        "moments"_a = "exact", "sigma_s_prime"_a = py::none(), "eta_below"_a = py::none(),
        "material"_a = py::none(),
        (std::string("Total diffuse reflectance (or with transmittance=True the total T) of a "
                     "model, as the 'total' row of `sssval profile --total`. ") +
         kMediumDoc)
            .c_str());

    m.def(
        "models",
        [] {
            py::list list;
            for (const ModelInfo& info : AllModels()) {
                py::dict d;
                d["name"] = std::string(info.name);
                d["title"] = std::string(info.title);
                d["light"] = ToString(info.part);
                d["handles_slab"] = info.handles_slab;
                d["origin"] = info.IsBuiltIn() ? "built-in" : info.origin;
                d["domain"] = info.handles_slab ? "semi-infinite media and slabs"
                                                : "semi-infinite media (slabs flagged "
                                                  "SEMI_INFINITE_ONLY)";
                list.append(d);
            }
            return list;
        },
        "The analytic models in report order: name, title, the light they describe "
        "(multiple, single, total), whether they model finite slabs, and their domain.");
    m.def(
        "materials",
        [] {
            py::list list;
            for (const MeasuredMaterial& material : MeasuredMaterials()) {
                py::dict d;
                d["name"] = std::string(material.name);
                d["sigma_s_prime"] =
                    py::make_tuple(material.sigma_s_prime[0], material.sigma_s_prime[1],
                                   material.sigma_s_prime[2]);
                d["sigma_a"] =
                    py::make_tuple(material.sigma_a[0], material.sigma_a[1], material.sigma_a[2]);
                d["eta"] = material.eta;
                list.append(d);
            }
            return list;
        },
        "The Jensen et al. 2001 measured presets (core/materials.h): name, sigma_s_prime and "
        "sigma_a per channel (R, G, B; mm^-1), eta. Use one as material='skin1:R'.");

    py::dict flag_bits;
    flag_bits["NOT_DEFINED"] = static_cast<unsigned>(kNotDefined);
    flag_bits["OUTSIDE_DOMAIN"] = static_cast<unsigned>(kOutsideDomain);
    flag_bits["NOT_CONVERGED"] = static_cast<unsigned>(kNotConverged);
    flag_bits["NEAR_FIELD_UNRELIABLE"] = static_cast<unsigned>(kNearFieldUnreliable);
    flag_bits["SEMI_INFINITE_ONLY"] = static_cast<unsigned>(kSemiInfiniteOnly);
    flag_bits["FIT_OUT_OF_RANGE"] = static_cast<unsigned>(kFitOutOfRange);
    flag_bits["NO_SOLUTION"] = static_cast<unsigned>(kNoSolution);
    flag_bits["OUTSIDE_TABLE"] = static_cast<unsigned>(kOutsideTable);
    flag_bits["TRUNCATED_TOTAL"] = static_cast<unsigned>(kTruncatedTotal);
    for (const auto& [name, bit] : flag_bits) m.attr(name) = bit;
    m.attr("FLAGS") = flag_bits;
    m.def(
        "describe_flags", [](unsigned flags) { return DescribeFlags(flags); }, "flags"_a,
        "The names of the set flags, comma-separated ('ok' when none), as in the CLI's CSV.");
}

}  // namespace sssval::python
