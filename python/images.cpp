// sssval.load_exr: an EXR file of AOV layers (render/exr_io.h, RENDERING.md section 4) as
// NumPy arrays, float32 as in the file (bitwise the values written).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "python/bindings.h"
#include "render/exr_io.h"

namespace sssval::python {
namespace {

using namespace pybind11::literals;

// A layer's interleaved RGB pixels (row-major from the top-left) as an (H, W, 3) array.
py::array_t<float> Pixels(const std::vector<float>& data, int width, int height) {
    py::array_t<float> a({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width),
                          static_cast<py::ssize_t>(3)});
    std::copy(data.begin(), data.end(), a.mutable_data());
    return a;
}

py::dict LoadExr(const std::string& path) {
    render::ExrFile file = [&] {
        py::gil_scoped_release release;
        return render::ReadExr(path);
    }();
    const render::AovImage& image = file.image;
    py::dict layers, errors;
    for (const render::AovLayer& layer : image.Layers()) {
        layers[py::str(layer.name)] = Pixels(layer.mean, image.Width(), image.Height());
        if (layer.HasStdError())
            errors[py::str(layer.name)] = Pixels(layer.std_error, image.Width(), image.Height());
    }
    return py::dict("layers"_a = layers, "stderr"_a = errors, "attributes"_a = file.attributes,
                    "width"_a = image.Width(), "height"_a = image.Height());
}

}  // namespace

void BindImages(py::module_& m) {
    m.def("load_exr", &LoadExr, "path"_a,
          "Reads an EXR file (e.g. `sssval render`'s render.exr) into a dict: 'layers' maps each "
          "AOV layer to an (H, W, 3) float32 array of means, 'stderr' the layers that have a "
          "standard error to theirs, 'attributes' the header's string attributes (provenance), "
          "and 'width', 'height'. A bad file raises ValueError 'PATH: problem'.");
}

}  // namespace sssval::python
