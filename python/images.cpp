// sssval.load_exr: an EXR file of AOV layers (render/exr_io.h, docs/rendering.md#4-error-maps) as
// NumPy arrays, float32 as in the file (bitwise the values written). sssval.imgdiff: the
// metrics of `sssval imgdiff` (compare/image/image_diff.h) as a dict, the same numbers as its
// metrics.json.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compare/image/image_diff.h"
#include "core/errors.h"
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

py::object ImageDiff(const std::string& reference, const std::string& test,
                     const std::optional<std::string>& out,
                     const std::optional<std::string>& layers,
                     const std::optional<std::string>& mask, const std::optional<std::string>& crop,
                     double eps, double alpha, bool flip, double ppd) {
    ImageDiffOptions options;
    if (layers) options.pairs = ParseImageLayerPairs(*layers);
    if (mask) options.mask = *mask;
    if (crop) options.crop = ParseCrop(*crop);
    if (!(eps > 0)) throw BadInput("eps must be > 0");
    if (!(alpha > 0 && alpha < 1)) throw BadInput("alpha must be in (0, 1)");
    options.eps = eps;
    options.alpha = alpha;
    options.region_alpha = alpha;  // as `sssval imgdiff`
    options.flip = flip;
    options.flip_ppd = ppd;  // checked by DiffImages
    const ImageStripOptions strip;
    std::string json;
    {
        py::gil_scoped_release release;
        const render::ExrFile r = render::ReadExr(reference);
        const render::ExrFile t = render::ReadExr(test);
        // As `sssval imgdiff`: an sssval MC render's standard errors carry spp - 1 dof.
        options.reference_dof = McStandardErrorDof(r.attributes);
        options.test_dof = McStandardErrorDof(t.attributes);
        const ImageDiffResult result = DiffImages(r.image, t.image, options);
        if (out) {
            std::filesystem::create_directories(*out);
            WriteImageDiffOutputs(*out, result, strip, {reference, test});
        }
        json = ImageDiffMetricsJson(result, strip, {reference, test});
    }
    return FromJson(nlohmann::ordered_json::parse(json));
}

}  // namespace

void BindImages(py::module_& m) {
    m.def("load_exr", &LoadExr, "path"_a,
          "Reads an EXR file (e.g. `sssval render`'s render.exr) into a dict: 'layers' maps each "
          "AOV layer to an (H, W, 3) float32 array of means, 'stderr' the layers that have a "
          "standard error to theirs, 'attributes' the header's string attributes (provenance), "
          "and 'width', 'height'. A bad file raises ValueError 'PATH: problem'.");
    m.def("imgdiff", &ImageDiff, "reference"_a, "test"_a, "out"_a = py::none(),
          "layers"_a = py::none(), "mask"_a = py::none(), "crop"_a = py::none(), "eps"_a = 1e-2,
          "alpha"_a = 0.01, "flip"_a = false, "ppd"_a = kFlipDefaultPpd,
          "Error metrics of a test EXR against a reference EXR, as `sssval imgdiff` computes "
          "them: returns the content of its metrics.json (per layer pair, channel r/g/b/y/rgb "
          "and region: means, bias %, MAE, RMSE, relMSE, MRSE, SMAPE, MAPE, percentiles, the "
          "z test, Welch's t-test with an sssval MC render's spp - 1 dof, the region bias). "
          "layers: 'beauty' or 'subsurface=sss+single,...'; mask: a reference layer; "
          "crop: 'x0,y0,x1,y1'. flip=True adds HDR-FLIP per pair (its 'flip' entry; ppd: "
          "pixels per degree of the viewing setup, default 67.02). With out=DIR also writes "
          "metrics.csv, errors.exr and the PNG "
          "strips there. Bad input raises ValueError with the CLI's message.");
}

}  // namespace sssval::python
