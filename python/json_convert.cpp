// Python values <-> JSON, for the configuration of sssval.mc (the MC config file's schema,
// mc/run/config.h) and for summaries handed back as dicts.
#include <pybind11/pybind11.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "python/bindings.h"

namespace sssval::python {

nlohmann::ordered_json ToJson(const py::handle& value, const std::string& where) {
    if (value.is_none()) return nullptr;
    // bool before int: True is an int in Python.
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
    if (PyLong_Check(value.ptr())) return value.cast<long long>();
    if (PyFloat_Check(value.ptr())) {
        const double x = value.cast<double>();
        // JSON has no NaN; "inf" is the schema's spelling of a semi-infinite thickness.
        if (std::isnan(x)) throw BadInput(where + " = nan: not a number");
        if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
        return x;
    }
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    if (py::isinstance<py::dict>(value)) {
        nlohmann::ordered_json object = nlohmann::ordered_json::object();
        for (const auto& [key, item] : value.cast<py::dict>()) {
            if (!py::isinstance<py::str>(key))
                throw BadInput(where + ": dictionary keys must be strings");
            const std::string name = key.cast<std::string>();
            object[name] = ToJson(item, where + "." + name);
        }
        return object;
    }
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
        nlohmann::ordered_json array = nlohmann::ordered_json::array();
        size_t i = 0;
        for (const py::handle item : value)
            array.push_back(ToJson(item, where + "[" + std::to_string(i++) + "]"));
        return array;
    }
    // NumPy scalars and 0-d arrays: integers through __index__, the rest through __float__.
    if (PyIndex_Check(value.ptr()))
        return py::int_(py::reinterpret_borrow<py::object>(value)).cast<long long>();
    if (py::hasattr(value, "__float__"))
        return ToJson(py::float_(py::reinterpret_borrow<py::object>(value)), where);
    throw BadInput(where + ": cannot convert a " +
                   py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>() +
                   " to a configuration value");
}

py::object FromJson(const nlohmann::ordered_json& value) {
    return py::module_::import("json").attr("loads")(value.dump());
}

py::object FromJson(const nlohmann::json& value) {
    return py::module_::import("json").attr("loads")(value.dump());
}

}  // namespace sssval::python
