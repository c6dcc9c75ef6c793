// The `sssval` Python module (issue 12): profiles, Monte Carlo runs, comparisons and images as
// NumPy arrays. Import it with PYTHONPATH=build/python (docs/guide/python.md).
//
// Errors: bad input (sssval::BadInput, core/errors.h: the CLI's UsageError, input-file errors)
// is ValueError with the same one-line message, a BadParameter named as its keyword argument
// ("pixel_samples: must be >= 1"); anything else keeps pybind11's mapping (std::runtime_error:
// RuntimeError).
#include <pybind11/pybind11.h>

#include <exception>

#include "core/errors.h"
#include "python/bindings.h"
#include "sssval/version.h"

namespace py = pybind11;

PYBIND11_MODULE(sssval, m) {
    m.doc() =
        "sssval: reference physics validator for subsurface scattering (MC ground truth, "
        "analytic diffusion profiles, comparisons), with NumPy arrays.";
    m.attr("__version__") = sssval::kVersion;
    m.attr("git_revision") = sssval::kGitRevision;
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const sssval::BadParameter& e) {
            PyErr_SetString(PyExc_ValueError, e.Message("", '_').c_str());
        } catch (const sssval::BadInput& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });
    sssval::python::BindProfiles(m);
    sssval::python::BindMc(m);
    sssval::python::BindCompare(m);
    sssval::python::BindImages(m);
    sssval::python::BindUserModels(m);
}
