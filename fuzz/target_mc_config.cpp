// The MC configuration file (`sssval mc --config`): mc/run/config.h.
#include "fuzz/fuzz_target.h"
#include "mc/run/config.h"

SSSVAL_FUZZ_TARGET(mc_config) {
    const sssval::JsonDocument doc = sssval::JsonDocument::Parse(
        std::string(data), "fuzz.json", sssval::kMcConfigFileLimits.max_depth);
    sssval::McConfig config;
    sssval::ReadMcConfig(doc, sssval::JsonPointer(""), config);
    sssval::ValidateMcConfig(config);
    (void)sssval::McConfigToJson(config).dump();
}
