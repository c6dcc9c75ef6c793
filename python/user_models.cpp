// sssval.register_model / sssval.unregister_model and sssval.Medium: a Python function as a
// model of diffusion/'s registry (issue 20, part 2), so that sssval.profile, sssval.total and
// sssval.compare (and anything else that takes model names) take it as a built-in model.
//
// fn(r, medium) is called with the whole NumPy array of radii a caller has (one call per
// medium and array: sssval.profile's radii, the renderer's table; sssval.compare integrates
// each bin adaptively and calls with the quadrature's nodes one at a time) and returns an
// array of the same length: R(r) in mm^-2 per unit power that entered the medium. The GIL is
// taken for each call, so the library may call from its own threads. A Python exception in fn
// becomes a ValueError naming the model; a NaN or an infinity is refused and a negative value
// flagged OUTSIDE_DOMAIN (diffusion/external/user_profile.h). Nothing identifies a
// function's values, so results that use it are never cached.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "core/format.h"
#include "diffusion/external/user_profile.h"
#include "diffusion/profile.h"
#include "python/bindings.h"

namespace sssval::python {
namespace {

using namespace pybind11::literals;

// What sssval.Medium shows a model function: the medium and its derived quantities.
struct PyMedium {
    OpticalParams p;
    double Thickness() const { return p.thickness; }
};

struct PythonModel {
    std::string name;
    py::object reflectance, transmittance, total;  // callables, or None
};

// Calls fn(r, medium) with the GIL held; the result as doubles, one per radius.
std::vector<double> CallVector(const PythonModel& model, const py::object& fn,
                               const OpticalParams& params, std::span<const double> r,
                               const char* quantity) {
    py::gil_scoped_acquire gil;
    try {
        py::array_t<double> radii(static_cast<py::ssize_t>(r.size()));
        std::copy(r.begin(), r.end(), radii.mutable_data());
        const py::object result = fn(radii, PyMedium{params});
        const auto values =
            py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
        if (!values || values.ndim() != 1 || static_cast<size_t>(values.size()) != r.size())
            throw BadInput("model '" + model.name + "': " + quantity +
                           " must return a 1-d array of " + std::to_string(r.size()) +
                           " numbers, one per radius");
        return std::vector<double>(values.data(), values.data() + values.size());
    } catch (py::error_already_set& e) {
        throw BadInput("model '" + model.name + "': " + quantity + " raised " + e.what());
    }
}

class PythonProfile final : public BatchedProfile {
  public:
    PythonProfile(std::shared_ptr<const PythonModel> model, const OpticalParams& params)
        : model_(std::move(model)), params_(params) {}

    void Reflectances(std::span<const double> r, std::span<Evaluation> out) const override {
        Evaluate(model_->reflectance, "R", r, out);
    }
    void Transmittances(std::span<const double> r, std::span<Evaluation> out) const override {
        if (model_->transmittance.is_none()) {
            for (Evaluation& e : out) e = {0.0, kNotDefined};
            return;
        }
        Evaluate(model_->transmittance, "T", r, out);
    }
    Evaluation TotalReflectance() const override {
        if (model_->total.is_none())
            return IntegrateProfile([this](double r) { return Reflectance(r); }, params_, 1e-8);
        double value = 0.0;
        {
            py::gil_scoped_acquire gil;
            try {
                value = model_->total(PyMedium{params_}).cast<double>();
            } catch (py::error_already_set& e) {
                throw BadInput("model '" + model_->name + "': total raised " + e.what());
            } catch (const py::cast_error&) {
                throw BadInput("model '" + model_->name + "': total must return a number");
            }
        }
        return CheckUserValue(value, kValid, "model '" + model_->name + "': total R");
    }
    Evaluation TotalTransmittance() const override {
        if (model_->transmittance.is_none()) return {0.0, kNotDefined};
        return IntegrateProfile([this](double r) { return Transmittance(r); }, params_, 1e-8);
    }

  private:
    void Evaluate(const py::object& fn, const char* quantity, std::span<const double> r,
                  std::span<Evaluation> out) const {
        const std::vector<double> values = CallVector(*model_, fn, params_, r, quantity);
        for (size_t i = 0; i < r.size(); ++i)
            out[i] = CheckUserValue(values[i], kValid,
                                    "model '" + model_->name + "': " + quantity +
                                        " at r = " + FormatSignificant(r[i], 17) + " mm");
    }

    std::shared_ptr<const PythonModel> model_;
    OpticalParams params_;
};

LightPart ParsePart(const std::string& part) {
    if (part == "multiple") return LightPart::kMultiple;
    if (part == "single") return LightPart::kSingle;
    if (part == "total") return LightPart::kTotal;
    throw BadInput("part '" + part + "' must be multiple, single or total");
}

// Python models registered in this session; unregistered at interpreter exit, before the
// registry (a static of the library) outlives the functions it holds.
std::vector<std::string>& Registered() {
    static std::vector<std::string> names;
    return names;
}

std::string Register(const std::string& name, const py::object& fn, const std::string& part,
                     const py::object& total, const py::object& transmittance, bool handles_slab,
                     const std::string& description) {
    if (!PyCallable_Check(fn.ptr())) throw BadInput("fn must be callable");
    for (const py::object* f : {&total, &transmittance})
        if (!f->is_none() && !PyCallable_Check(f->ptr()))
            throw BadInput("total and transmittance must be callables or None");
    auto model = std::make_shared<PythonModel>();
    model->name = name;
    model->reflectance = fn;
    model->total = total;
    model->transmittance = transmittance;
    static unsigned long generation = 0;
    ModelInfo info;
    info.name = name;
    info.title = description.empty() ? "Python function " + name : description;
    info.part = ParsePart(part);
    info.handles_slab = handles_slab;
    info.origin = "python";
    // Not a content: a registration, so that per-process tables (the renderer's) are not
    // reused across a redefinition.
    info.content_key = "python:" + std::to_string(++generation);
    info.cacheable = false;
    info.make = [model](const OpticalParams& params, const ModelOptions&) {
        params.Validate();
        return std::unique_ptr<Profile>(std::make_unique<PythonProfile>(model, params));
    };
    const ModelInfo* existing = FindModel(name);
    if (existing && !existing->IsBuiltIn() && existing->origin != "python")
        throw BadInput("model name '" + name + "' is taken (" + existing->origin + ")");
    RegisterModel(std::move(info), /*replace=*/true);
    std::vector<std::string>& names = Registered();
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    return name;
}

}  // namespace

void BindUserModels(py::module_& m) {
    py::class_<PyMedium>(m, "Medium",
                         "The medium a registered model is evaluated for (lengths mm, "
                         "coefficients mm^-1).")
        .def_property_readonly("mua", [](const PyMedium& x) { return x.p.sigma_a; })
        .def_property_readonly("mus", [](const PyMedium& x) { return x.p.sigma_s; })
        .def_property_readonly("g", [](const PyMedium& x) { return x.p.g; })
        .def_property_readonly("eta", [](const PyMedium& x) { return x.p.eta; })
        .def_property_readonly("thickness", &PyMedium::Thickness,
                               "slab thickness (mm); inf for a semi-infinite medium")
        .def_property_readonly("eta_below", [](const PyMedium& x) { return x.p.EtaBelow(); })
        .def_property_readonly("sigma_t_prime",
                               [](const PyMedium& x) { return x.p.SigmaTReduced(); })
        .def_property_readonly("albedo_prime",
                               [](const PyMedium& x) { return x.p.AlbedoReduced(); })
        .def_property_readonly(
            "mfp", [](const PyMedium& x) { return x.p.MeanFreePath(); },
            "transport mean free path 1 / sigma_t' (mm)")
        .def("__repr__", [](const PyMedium& x) { return "sssval.Medium(" + x.p.Describe() + ")"; });

    m.def("register_model", &Register, "name"_a, "fn"_a, py::kw_only(), "part"_a = "multiple",
          "total"_a = py::none(), "transmittance"_a = py::none(), "handles_slab"_a = false,
          "description"_a = "",
          "Registers fn(r, medium) -> R(r) (mm^-2 per entered photon; r an array of radii in "
          "mm, medium an sssval.Medium) as model NAME; returns NAME. Every entry point that "
          "takes models then takes it by name (profile, total, compare, models). part: "
          "'multiple', 'single' or 'total' (the MC tally it is paired with); total(medium) -> "
          "the total R (default: R integrated numerically); transmittance(r, medium) -> T(r) "
          "of a slab; handles_slab: whether fn models a finite thickness. Registering a "
          "Python model's name again replaces it; a built-in or a table's name is refused.");
    m.def(
        "unregister_model",
        [](const std::string& name) {
            const ModelInfo* info = FindModel(name);
            if (!info || info->origin != "python")
                throw BadInput("no Python model named '" + name + "'");
            UnregisterModel(name);
            std::vector<std::string>& names = Registered();
            names.erase(std::remove(names.begin(), names.end(), name), names.end());
        },
        "name"_a, "Removes a model registered with register_model.");
    py::module_::import("atexit").attr("register")(py::cpp_function([] {
        for (const std::string& name : Registered()) UnregisterModel(name);
        Registered().clear();
    }));
}

}  // namespace sssval::python
