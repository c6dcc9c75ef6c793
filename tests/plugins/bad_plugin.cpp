// Plugins that go wrong, one per compile definition (tests/CMakeLists.txt builds each), for
// the bad-plugin tests of tests/cli/test_cli_plugins.cpp. Written in C++ so that one of them
// can throw through the C interface, as a careless C++ plugin would.
#include <cmath>
#include <stdexcept>

#include "sssval/plugin.h"

namespace {

int Reflectance(const sssval_medium* m, const double* r, size_t n, double* out, unsigned*) {
#if defined(SSSVAL_BAD_PLUGIN_THROWS)
    throw std::runtime_error("the plugin's own error");
#endif
#if defined(SSSVAL_BAD_PLUGIN_STATUS)
    return 3;
#endif
    for (size_t i = 0; i < n; ++i) {
#if defined(SSSVAL_BAD_PLUGIN_NAN)
        out[i] = r[i] > 1.0 ? std::nan("") : 1.0;
#elif defined(SSSVAL_BAD_PLUGIN_NEGATIVE)
        out[i] = -m->mua * r[i];
#else
        out[i] = m->mua * std::exp(-r[i]);
#endif
    }
    (void)m;
    (void)r;
    return 0;
}

const char* const kName =
#if defined(SSSVAL_BAD_PLUGIN_BUILTIN_NAME)
    "dipole";
#else
    "badmodel";
#endif

const sssval_model kModels[] = {
    {kName, "a plugin that goes wrong", SSSVAL_LIGHT_MULTIPLE, 0, 1, Reflectance, nullptr, nullptr,
     nullptr},
    {kName, "the same name again", SSSVAL_LIGHT_MULTIPLE, 0, 1, Reflectance, nullptr, nullptr,
     nullptr},
};

#if defined(SSSVAL_BAD_PLUGIN_DUPLICATE)
constexpr size_t kCount = 2;
#else
constexpr size_t kCount = 1;
#endif

#if defined(SSSVAL_BAD_PLUGIN_ABI)
constexpr unsigned kAbi = SSSVAL_PLUGIN_ABI_VERSION + 98;
#else
constexpr unsigned kAbi = SSSVAL_PLUGIN_ABI_VERSION;
#endif

const sssval_plugin kPlugin = {kAbi, "bad plugin", kCount, kModels};

}  // namespace

#if !defined(SSSVAL_BAD_PLUGIN_NO_ENTRY)
extern "C" const sssval_plugin* sssval_plugin_entry(void) {
    return &kPlugin;
}
#else
extern "C" const sssval_plugin* some_other_symbol(void) {
    return &kPlugin;
}
#endif
