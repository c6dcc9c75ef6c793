#pragma once
// Running an MC render to its stop rule (`sssval render --method mc`), with progress,
// checkpoints and signals, as `sssval mc` runs transport (mc/run/run_loop.h).
//
// The render advances in passes that end at 1, 2, 4, ..., L samples per pixel, then every L,
// L = 16 or, for an image of fewer than 2^14 pixels, the power of two up to 1024 that gives a
// pass 2^18 paths (RenderMcPass is all-or-nothing per pass, and bitwise independent of the
// pass split), so:
//   - a target error (relative standard error of the beauty's image mean over the object mask,
//     worst channel) is checked at powers of two from 4 spp: where a target run stops depends
//     only on the scene, the seed and the target, never on timing or threads;
//   - a time limit or a signal stops after, or inside, a pass: the image is that of the
//     completed passes (a stopped pass is dropped), marked partial for a signal;
//   - checkpoints hold the exact sums (McRenderSums) in a binary file with an FNV-1a 64 digest;
//     resuming continues the sample sequence, so a resumed render is bitwise the uninterrupted
//     one.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "core/errors.h"
#include "core/process_group.h"
#include "render/mc_renderer.h"

namespace sssval::render {

struct McRenderStop {
    std::uint64_t spp = 16;         ///< samples per pixel (with a target: the most it may take)
    double target_rel_error = 0.0;  ///< 0 = off
    double time_limit = 0.0;        ///< seconds, 0 = none
};

struct McRenderControl {
    /// The processes the render is spread over (MPI ranks): each renders interleaved rows of
    /// every pass (RowShare) and the passes are combined exactly, so that the image is bitwise
    /// the one-process image; rank 0 alone writes checkpoints. Null or one process: this one.
    const ProcessGroup* processes = nullptr;
    bool progress = false;          ///< a progress line on stderr
    double checkpoint_every = 0.0;  ///< seconds; 0 = at the end only
    std::string checkpoint_path;    ///< empty = no checkpoints
    bool handle_signals = true;
};

struct McRenderOutcome {
    McRenderSums sums;
    double wall_seconds = 0.0;  ///< rendering samples, over every invocation of this render
    /// This invocation's building of the walk geometry (RenderScene::PrepareWalks), before the
    /// samples' clock starts.
    double prepare_seconds = 0.0;
    std::string stop_reason;  ///< "spp", "target_rel_error", "time_limit" or "interrupted"
    int signal = 0;
    double worst_rel_error = 0.0;  ///< MaskedRelativeError at the end
};

/// \brief The end of the pass that starts after `done` samples per pixel of a `goal`-spp render
///        of `pixels` pixels (the schedule above).
std::uint64_t McRenderPassEnd(std::uint64_t done, std::uint64_t goal, std::uint64_t pixels);

/// \brief Renders from `start` (empty sums, or a checkpoint's) to the stop rule.
/// \param header the checkpoint header to write (scene, options, provenance); wall and
///        sample counts are added
McRenderOutcome RunMcRender(const RenderScene& scene, const McRenderOptions& options,
                            const McRenderStop& stop, McRenderSums start, double start_wall,
                            const McRenderControl& control, const nlohmann::json& header);

/// A checkpoint read back.
struct McRenderCheckpoint {
    nlohmann::json header;  ///< as given to RunMcRender, plus "wall_seconds" and counters
    McRenderSums sums;
    double wall_seconds = 0.0;
};

/// \brief Writes a checkpoint atomically (temporary file, then rename).
void WriteMcRenderCheckpoint(const std::string& path, const nlohmann::json& header,
                             const McRenderSums& sums, double wall_seconds);

/// \brief Reads a checkpoint.
/// \throw BadInput "PATH: ..." for a missing, truncated, foreign or altered file,
///        or one whose header and sums disagree (samples 0, paths != samples x pixels x 3,
///        lost paths above paths, a negative radiance sum or second moment, a mask sum outside
///        [0, samples], a negative depth sum)
///        (the digest, the magic, sizes that disagree with the header), or one written by a
///        build of other results versions (core/results_version.h), whose samples this build's
///        must not be added to
McRenderCheckpoint ReadMcRenderCheckpoint(const std::string& path);

}  // namespace sssval::render
