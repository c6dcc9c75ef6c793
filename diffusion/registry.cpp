// The table behind AllModels(): one row per built-in model, in report order (each factory is
// declared in its model's own header), and the user models registered after them.
#include <stdexcept>

#include "core/errors.h"
#include "diffusion/better_dipole.h"
#include "diffusion/burley.h"
#include "diffusion/dipole.h"
#include "diffusion/dirpole.h"
#include "diffusion/extended_source.h"
#include "diffusion/multipole.h"
#include "diffusion/photon_beam_diffusion.h"
#include "diffusion/profile.h"
#include "diffusion/quantized_diffusion.h"
#include "diffusion/single_scattering.h"

namespace sssval {

namespace {

// The built-in rows first; RegisterModel appends user models. A list, so that a reference to
// one model stays valid while others are registered or removed.
std::list<ModelInfo>& Models() {
    static std::list<ModelInfo> models = {
        {"dipole", "classical dipole [Jensen2001]", LightPart::kMultiple, false,
         &MakeDipoleProfile},
        {"bd", "better dipole [dEon2012]", LightPart::kMultiple, false, &MakeBetterDipoleProfile},
        {"qd", "quantized diffusion [dEonIrving2011]", LightPart::kMultiple, true,
         &MakeQuantizedDiffusionProfile},
        {"multipole", "classical multipole [DonnerJensen2005]", LightPart::kMultiple, true,
         &MakeMultipoleProfile},
        {"pbd", "photon beam diffusion, multiple scattering [Habel13pbd]", LightPart::kMultiple,
         false, &MakePhotonBeamDiffusionProfile},
        {"burley", "normalized diffusion, A = MC total [ChristensenBurley2015]", LightPart::kTotal,
         false, &MakeBurleyProfile},
        {"burley-bd", "normalized diffusion, A = better-dipole total [ChristensenBurley2015]",
         LightPart::kTotal, false, &MakeBurleyBetterDipoleProfile},
        {"burley-dt",
         "normalized diffusion, diffuse-transmission fit, A = MC total [ChristensenBurley2015]",
         LightPart::kTotal, false, &MakeBurleyDiffuseTransmissionProfile},
        {"burley-dmfp",
         "normalized diffusion, dmfp fit (l = 1/sigma_tr), A = MC total [ChristensenBurley2015]",
         LightPart::kTotal, false, &MakeBurleyDmfpProfile},
        {"dirpole", "directional dipole, total light [Frisvad2014]", LightPart::kTotal, false,
         &MakeDirpoleProfile},
        {"ss", "single scattering, pbrt-v3 estimator [Habel13pbd, pbrt-v3]", LightPart::kSingle,
         false, &MakeSingleScatteringProfile},
        {"ss-exact", "single scattering, exact quadrature [Jensen2001, Habel13pbd]",
         LightPart::kSingle, false, &MakeExactSingleScatteringProfile},
        {"ext", "extended-source diffusion, exact quadrature", LightPart::kMultiple, true,
         &MakeExtendedSourceProfile},
    };
    return models;
}

}  // namespace

const std::list<ModelInfo>& AllModels() {
    return Models();
}

void RegisterModel(ModelInfo info, bool replace) {
    CheckModelName(info.name);
    if (info.IsBuiltIn()) throw BadInput("model '" + info.name + "': no origin");
    std::list<ModelInfo>& models = Models();
    for (ModelInfo& existing : models) {
        if (existing.name != info.name) continue;
        if (existing.IsBuiltIn())
            throw BadInput("model name '" + info.name + "' is a built-in model's; choose another");
        // The same file under the same name again (a spec read twice): nothing to do.
        if (!info.content_key.empty() && existing.content_key == info.content_key &&
            existing.origin == info.origin)
            return;
        if (!replace)
            throw BadInput("model name '" + info.name + "' given twice (" + existing.origin + ", " +
                           info.origin + ")");
        existing = std::move(info);
        return;
    }
    models.push_back(std::move(info));
}

bool UnregisterModel(std::string_view name) {
    std::list<ModelInfo>& models = Models();
    for (auto it = models.begin(); it != models.end(); ++it)
        if (it->name == name && !it->IsBuiltIn()) {
            models.erase(it);
            return true;
        }
    return false;
}

}  // namespace sssval
