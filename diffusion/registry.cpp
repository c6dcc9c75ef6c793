// The table behind AllModels(): one row per model, in report order. Each factory is declared
// in its model's own header.
#include "diffusion/better_dipole.h"
#include "diffusion/burley.h"
#include "diffusion/dipole.h"
#include "diffusion/extended_source.h"
#include "diffusion/multipole.h"
#include "diffusion/photon_beam_diffusion.h"
#include "diffusion/profile.h"
#include "diffusion/quantized_diffusion.h"
#include "diffusion/single_scattering.h"

namespace sssval {

std::span<const ModelInfo> AllModels() {
    static const ModelInfo kModels[] = {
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
        {"ss", "single scattering, pbrt-v3 estimator [Habel13pbd, pbrt-v3]", LightPart::kSingle,
         false, &MakeSingleScatteringProfile},
        {"ss-exact", "single scattering, exact quadrature [Jensen2001, Habel13pbd]",
         LightPart::kSingle, false, &MakeExactSingleScatteringProfile},
        {"ext", "extended-source diffusion, exact quadrature", LightPart::kMultiple, true,
         &MakeExtendedSourceProfile},
    };
    return kModels;
}

}  // namespace sssval
