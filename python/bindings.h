#pragma once
// The `sssval` Python module (issue 12): one Bind* function per concern, each in its own file.
// The bindings are thin: they convert arguments and results and call the library; every number
// comes from the same functions the CLI calls, and bad arguments raise ValueError with the
// CLI's one-line message.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace sssval::python {

namespace py = pybind11;

/// \brief sssval.profile, sssval.total, sssval.models, sssval.materials, the flag names.
void BindProfiles(py::module_& m);
/// \brief sssval.mc, sssval.load_mc and the McResult class.
void BindMc(py::module_& m);
/// \brief sssval.compare.
void BindCompare(py::module_& m);
/// \brief sssval.load_exr.
void BindImages(py::module_& m);
/// \brief sssval.register_model, sssval.unregister_model, sssval.Medium.
void BindUserModels(py::module_& m);

/// \brief A Python value (dict, list, tuple, str, bool, int, float, None, NumPy scalars) as
///        JSON; throws ValueError naming `where` for anything else or a non-finite float.
nlohmann::ordered_json ToJson(const py::handle& value, const std::string& where);
/// \brief A JSON value as Python objects (through the json module: dicts keep their order).
py::object FromJson(const nlohmann::ordered_json& value);
py::object FromJson(const nlohmann::json& value);

}  // namespace sssval::python
