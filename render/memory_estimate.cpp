// Render memory estimates; see memory_estimate.h.
#include "render/memory_estimate.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "core/errors.h"
#include "render/diffusion_renderer.h"
#include "render/illumination_map.h"
#include "render/mc_renderer.h"

namespace sssval::render {

std::uint64_t McRenderBytesPerPixel() {
    const std::uint64_t sums = (4 * kRadianceAovs * 3 + 5) * sizeof(double);
    // means and standard errors of the AOVs and of their two halves, mask, normal, depth
    const std::uint64_t image = (6 * kRadianceAovs * 3 + 3 * 3) * sizeof(float);
    return 2 * sums + sums + image;  // start and running sums, checkpoint bytes, the image
}

std::uint64_t DiffusionRenderBytesPerPixel() {
    const std::uint64_t accumulators = (kDiffusionAovs * 3 + 5) * sizeof(double);
    const std::uint64_t image = (kDiffusionAovs * 3 + 3 * 3) * sizeof(float);
    return accumulators + image;
}

std::uint64_t IlluminationPointBytes() {
    return 2 * sizeof(IlluminationPoint);
}

std::uint64_t PhysicalMemoryBytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page_size = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0) return 0;
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size);
}

std::string FormatBytes(std::uint64_t bytes) {
    char text[64];
    const double gb = static_cast<double>(bytes) / 1e9;
    if (gb >= 1.0)
        std::snprintf(text, sizeof text, "%.3g GB", gb);
    else
        std::snprintf(text, sizeof text, "%.3g MB", static_cast<double>(bytes) / 1e6);
    return text;
}

void CheckRenderFitsInMemory(const std::string& what, std::uint64_t bytes, std::uint64_t physical) {
    if (physical == 0 || bytes <= physical) return;
    throw BadInput(what + " needs about " + FormatBytes(bytes) +
                   " of memory, but this machine has " + FormatBytes(physical) +
                   " (physical memory): render a smaller image");
}

}  // namespace sssval::render
