// Profile tables (`--profile NAME=FILE`, diffusion/external/table_model.h): parsed as the CLI
// reads them, then each channel's profile built for its own medium and evaluated, so the
// interpolant and the totals run on whatever the parser accepts.
#include <memory>

#include "diffusion/external/table_model.h"
#include "fuzz/fuzz_target.h"

SSSVAL_FUZZ_TARGET(profile_table) {
    auto table =
        std::make_shared<const sssval::ProfileTable>(sssval::ParseProfileTable(data, "fuzz.csv"));
    for (const sssval::TableChannel& channel : table->channels) {
        const auto profile = sssval::MakeTableProfile(table, channel.medium);
        for (double r : {0.0, channel.r.front(), 0.5 * (channel.r.front() + channel.r.back()),
                         channel.r.back(), 1e300})
            (void)profile->Reflectance(r), (void)profile->Transmittance(r);
        (void)profile->TotalReflectance();
        (void)profile->TotalTransmittance();
    }
}
