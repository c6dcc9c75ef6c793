#include "scene/swiss_file.h"

#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/materials.h"
#include "diffusion/artist_inversion.h"
#include "diffusion/profile.h"
#include "scene/material_preset.h"

namespace sssval::scene {
namespace {

std::string Show(double x) {
    std::string text = nlohmann::json(x).dump();
    if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0)
        text.resize(text.size() - 2);
    return text;
}

class SwissReader {
  public:
    explicit SwissReader(const JsonDocument& doc) : doc_(doc) {}

    double Number(const JsonPointer& p, double lo, double hi, bool open_lo, bool open_hi) const {
        const double x = doc_.Number(p);
        const bool ok_lo = open_lo ? x > lo : x >= lo;
        const bool ok_hi = open_hi ? x < hi : x <= hi;
        if (!(ok_lo && ok_hi))
            doc_.Fail(p, "must be in " + std::string(open_lo ? "(" : "[") + Show(lo) + ", " +
                             (std::isinf(hi) ? std::string("inf") : Show(hi)) +
                             (open_hi ? ")" : "]") + ", got " + Show(x));
        return x;
    }
    double Weight(const JsonPointer& p, double fallback) const {
        return doc_.Has(p) ? Number(p, 0.0, kInfinity, false, true) : fallback;
    }
    SwissRgb Color(const JsonPointer& p, double lo, double hi, bool open_lo, bool open_hi) const {
        const nlohmann::json& v = doc_.At(p);
        if (v.is_array()) {
            if (v.size() != 3)
                doc_.Fail(p, "must be a number or an array of 3 numbers, got an array of " +
                                 std::to_string(v.size()));
            SwissRgb c;
            for (std::size_t i = 0; i < 3; ++i) c[i] = Number(p / i, lo, hi, open_lo, open_hi);
            return c;
        }
        const double x = Number(p, lo, hi, open_lo, open_hi);
        return {x, x, x};
    }

    SwissLayerSpec Layer(const JsonPointer& p, double eta) const {
        doc_.CheckObject(
            p, {"model", "max_error", "thickness", "weight", "front_weight", "back_weight", "mua",
                "mus", "g", "preset", "scatter_color", "scatter_radius"});
        SwissLayerSpec l;
        l.weight = Weight(p / "weight", 1.0);
        l.front_weight = Weight(p / "front_weight", 1.0);
        l.back_weight = Weight(p / "back_weight", 1.0);
        const JsonPointer where = doc_.Has(p / "model") ? p / "model" : p;
        l.where = doc_.Name() + ":" + std::to_string(doc_.Line(where)) + ": key '" +
                  DisplayPath(where) + "'";
        const ModelInfo* info = FindModel(l.model);
        if (doc_.Has(p / "model")) {
            l.model = doc_.String(p / "model");
            info = FindModel(l.model);
            if (l.model != "auto" && (!info || info->part == LightPart::kSingle))
                doc_.Fail(p / "model",
                          "unknown diffusion model \"" + l.model +
                              "\" (use dipole, bd, qd, multipole, pbd, burley, ext, or auto with "
                              "max_error)");
        }
        if (l.model == "auto") {
            if (!doc_.Has(p / "max_error"))
                doc_.Fail(p / "model",
                          "\"auto\" needs \"max_error\" (the largest validated l1 "
                          "error accepted, e.g. 0.05)");
            l.max_error = Number(p / "max_error", 0.0, kInfinity, false, true);
            if (doc_.Has(p / "scatter_color") || doc_.Has(p / "scatter_radius"))
                doc_.Fail(p / "model",
                          "\"auto\" needs the medium as mua + mus or a preset: scatter_color + "
                          "scatter_radius are inverted with a named model");
        } else if (doc_.Has(p / "max_error")) {
            doc_.Fail(p / "max_error", "only with \"model\": \"auto\"");
        }
        if (doc_.Has(p / "thickness")) {
            const nlohmann::json& t = doc_.At(p / "thickness");
            if (t.is_string()) {
                if (t.get<std::string>() != "auto")
                    doc_.Fail(p / "thickness", "must be a number of mm > 0 or \"auto\", got \"" +
                                                   t.get<std::string>() + "\"");
                l.auto_thickness = true;
            } else {
                l.thickness = Number(p / "thickness", 0.0, kInfinity, true, true);
            }
            if (info && !info->handles_slab)
                doc_.Fail(p / "thickness", "model " + l.model +
                                               " is semi-infinite; a layer with a thickness "
                                               "needs a slab model (multipole, qd, ext) or auto");
        }
        const int kinds = (doc_.Has(p / "mua") || doc_.Has(p / "mus") ? 1 : 0) +
                          (doc_.Has(p / "preset") ? 1 : 0) +
                          (doc_.Has(p / "scatter_color") || doc_.Has(p / "scatter_radius") ? 1 : 0);
        if (kinds != 1)
            doc_.Fail(p,
                      "needs exactly one medium: mua + mus, preset, or scatter_color + "
                      "scatter_radius");
        for (Medium& m : l.media) m.n = eta;
        if (doc_.Has(p / "g")) {
            const SwissRgb g = Color(p / "g", -1.0, 1.0, true, true);
            for (std::size_t c = 0; c < 3; ++c) l.media[c].g = g[c];
        }
        if (doc_.Has(p / "preset")) {
            if (doc_.Has(p / "g")) doc_.Fail(p / "g", "a preset has g = 0 (Jensen 2001)");
            const MeasuredMaterial& row = PresetAt(doc_, p / "preset");
            for (std::size_t c = 0; c < 3; ++c) {
                l.media[c].sigma_a = row.sigma_a[c];
                l.media[c].sigma_s = row.sigma_s_prime[c];
            }
        } else if (doc_.Has(p / "mua") || doc_.Has(p / "mus")) {
            const SwissRgb mua = Color(p / "mua", 0.0, kInfinity, false, true);
            const SwissRgb mus = Color(p / "mus", 0.0, kInfinity, false, true);
            for (std::size_t c = 0; c < 3; ++c) {
                l.media[c].sigma_a = mua[c];
                l.media[c].sigma_s = mus[c];
            }
        } else {
            const SwissRgb color = Color(p / "scatter_color", 0.0, 1.0, true, true);
            const SwissRgb radius = Color(p / "scatter_radius", 0.0, kInfinity, true, true);
            static constexpr const char* kChannel[] = {"R", "G", "B"};
            for (std::size_t c = 0; c < 3; ++c) {
                ArtistSurface surface;
                surface.eta = eta;
                surface.g = l.media[c].g;
                const ArtistSolution s =
                    InvertArtistTarget(l.model, ArtistTarget{color[c], radius[c]}, surface);
                if (!s.params)
                    doc_.Fail(p / "scatter_color", "no medium of model " + l.model +
                                                       " has this colour in channel " +
                                                       kChannel[c] + ": " + s.reason);
                l.media[c].sigma_a = s.params->sigma_a;
                l.media[c].sigma_s = s.params->sigma_s;
            }
        }
        // The one validation of the layer's medium (docs/design.md#one-medium), at the layer.
        static constexpr const char* kChannels[] = {"R", "G", "B"};
        for (std::size_t c = 0; c < 3; ++c) {
            try {
                l.media[c].ValidateCoefficients();
            } catch (const BadInput& e) {
                doc_.Fail(p, std::string("channel ") + kChannels[c] + ": " + e.what());
            }
        }
        return l;
    }

    PhongSpec Lobe(const JsonPointer& p) const {
        doc_.CheckObject(p, {"color", "weight", "exponent", "glossiness", "ior", "traced"});
        PhongSpec s;
        if (doc_.Has(p / "color")) s.color = Color(p / "color", 0.0, 1.0, false, false);
        s.weight = doc_.Has(p / "weight") ? Number(p / "weight", 0.0, 1.0, false, false) : 1.0;
        if (doc_.Has(p / "exponent") && doc_.Has(p / "glossiness"))
            doc_.Fail(p / "glossiness", "give exponent or glossiness, not both");
        if (doc_.Has(p / "exponent")) s.exponent = Number(p / "exponent", 0.0, 1e6, false, false);
        if (doc_.Has(p / "glossiness"))
            s.exponent = GlossinessToExponent(Number(p / "glossiness", 0.0, 1.0, false, false));
        if (doc_.Has(p / "ior")) s.ior = Number(p / "ior", 0.0, kInfinity, true, true);
        if (doc_.Has(p / "traced")) s.traced = doc_.Bool(p / "traced");
        return s;
    }

    std::string Choice(const JsonPointer& p, const char* a, const char* b) const {
        const std::string v = doc_.String(p);
        if (v != a && v != b)
            doc_.Fail(p, "must be \"" + std::string(a) + "\" or \"" + b + "\", got \"" + v + "\"");
        return v;
    }

  private:
    const JsonDocument& doc_;
};

}  // namespace

double GlossinessToExponent(double glossiness) {
    return std::pow(10.0, 3.0 * glossiness) - 1.0;
}

SwissSpec ReadSwissMaterial(const JsonDocument& doc, const JsonPointer& p,
                            TranslucentMaterial& physical) {
    doc.CheckObject(p, {"type", "ior", "top", "middle", "bottom", "single_scattering", "diffuse",
                        "blend", "specular", "layering"});
    const SwissReader r(doc);
    SwissSpec s;
    const double eta = doc.Has(p / "ior") ? r.Number(p / "ior", 0.0, kInfinity, true, true) : 1.3;
    static constexpr const char* kLayers[] = {"top", "middle", "bottom"};
    doc.At(p / "top");  // required
    for (std::size_t l = 0; l < 3; ++l)
        if (doc.Has(p / kLayers[l])) s.layers[l] = r.Layer(p / kLayers[l], eta);
    if (doc.Has(p / "single_scattering")) s.single_scattering = doc.Bool(p / "single_scattering");
    if (doc.Has(p / "diffuse")) {
        const JsonPointer d = p / "diffuse";
        doc.CheckObject(d, {"color", "weight"});
        if (doc.Has(d / "color")) s.diffuse_color = r.Color(d / "color", 0.0, 1.0, false, false);
        s.diffuse_weight = r.Weight(d / "weight", 1.0);
    }
    if (doc.Has(p / "blend")) s.blend_add = r.Choice(p / "blend", "screen", "add") == "add";
    if (doc.Has(p / "layering"))
        s.additive = r.Choice(p / "layering", "layered", "additive") == "additive";
    if (doc.Has(p / "specular")) {
        const std::size_t n = doc.ArraySize(p / "specular");
        if (n > 2) doc.Fail(p / "specular", "at most 2 lobes, got " + std::to_string(n));
        for (std::size_t k = 0; k < n; ++k) s.lobes[k] = r.Lobe(p / "specular" / k);
    }
    const SwissLayerSpec& top = s.layers[0];
    physical.channels = top.media;  // n = eta, the material's ior
    physical.origin = "swiss top layer";
    return s;
}

}  // namespace sssval::scene
