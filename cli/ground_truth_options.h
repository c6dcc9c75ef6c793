#pragma once
// The options of the Monte Carlo ground truth that `sssval validate-render` and
// `sssval validate-external` share (--spp, --target-rel-error, --seed, --threads, --cache-dir,
// --no-cache), their parsing, the cache directory kept across an interruption, and the command
// line both record in their reports. (Not compare/mc_reference.h's McReferenceSettings: that is
// the plane-parallel MC of the profile comparisons.)

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "cli/render.h"
#include "compare/image/render_cache.h"

namespace sssval::cli {

struct GroundTruthSettings {
    RenderCommon common;  ///< scene, --width/--height, --seed, --threads, --out, --quiet
    std::string spp, target, cache_dir = kDefaultRenderCacheDir;
    bool no_cache = false;
};

/// \brief Adds --spp, --target-rel-error, --cache-dir, --no-cache, --threads and --quiet (each
///        subcommand adds --seed, --width, --height and --out itself, with its own help).
void AddGroundTruthOptions(CLI::App& sub, GroundTruthSettings& s);

/// The parsed MC ground-truth settings.
struct GroundTruthRun {
    render::McRenderOptions mc;
    render::McRenderStop stop;
    RenderCacheControl cache;
};

/// \throw UsageError naming the option
GroundTruthRun ParseGroundTruth(const GroundTruthSettings& s);

/// \brief Creates the cache directory (unless the cache is off; a bad one is exit 2 up front)
///        and runs work, keeping the directory afterwards, also when an MC render in it is
///        interrupted by a signal (its checkpoint resumes the next run).
/// \return 128 + the signal after an interruption (its message printed as "sssval NAME: ..."),
///         else nothing
std::optional<int> RunWithRenderCache(const RenderCacheControl& cache, const std::string& name,
                                      const std::function<void()>& work);

/// \brief "sssval NAME SCENE" and every option given (values as typed), for provenance.
std::string ValidationCommandLine(const CLI::App& command, const std::string& name,
                                  const std::string& scene);

}  // namespace sssval::cli
