#pragma once
// A cache of Monte Carlo results (issue 4, section 1), so that re-running a report, a sweep or
// a gate is instant.
//
// Key: the full resolved configuration (McConfigToJson: medium, source, bins, estimator,
// boundary mode, roulette, stop rule, photon count and seed) together with the Monte Carlo
// results version (core/results_version.h: not the program version, git revision or source
// bytes, so a release or an edit that changes no result keeps the cache), as one canonical
// JSON text. The entry lives in
// CACHE_DIR/<16 hex digits of the FNV-1a 64-bit hash of that text>/ and holds the result files
// of `sssval mc` (summary.json, rd.csv, tt.csv) plus cache_key.json, the full key text: a hit
// requires the stored text to equal the key exactly, so a hash collision is a miss, never a
// wrong result. The thread count is not in the key: results are bitwise identical for any.
//
// Entries are written into a temporary directory next to the entry and renamed into place,
// so an interrupted run leaves no entry that could be mistaken for a result. Concurrent
// processes may fill one entry (issue 14, point 8): the first rename wins, the others find
// its complete entry and discard their copies; a published entry is never removed while
// another process may read it (a damaged one is renamed aside first, atomically). A run that did
// not complete (interrupted, or cut by a time limit, which depends on timing) is not cached.

#include <optional>
#include <string>

#include "core/errors.h"
#include "mc/run/config.h"
#include "mc/run/output.h"
#include "mc/run/run_loop.h"

namespace sssval {

/// Default cache directory, relative to the working directory.
inline constexpr const char* kDefaultMcCacheDir = "results/cache";

/// \brief The canonical key text of a configuration (JSON: config, mc_results_version).
std::string McCacheKeyText(const McConfig& config);

/// \brief 16 lower-case hex digits: the FNV-1a 64-bit hash of McCacheKeyText(config).
std::string McCacheKey(const McConfig& config);

/// An MC result obtained through the cache.
struct CachedMcResult {
    McResultFile result;
    bool hit = false;  ///< true when read from an existing entry (no photon was simulated)
    std::string dir;   ///< directory the result files are in
};

/// \brief Runs config to completion and writes its result files into dir, atomically
///        (a temporary sibling directory renamed into place; an existing dir is replaced).
/// \throw BadInput for an invalid configuration (naming the field)
/// \throw std::runtime_error when the run was interrupted or the files cannot be written
McResultFile RunMcIntoDir(const McConfig& config, const std::string& dir,
                          const McRunControl& control);

/// \brief The cached result of config, if the cache holds a complete one (hit = true).
std::optional<CachedMcResult> LookUpMc(const McConfig& config, const std::string& cache_dir);

/// \brief RunOrLoadMc without the look-up: runs config and stores it into the cache. For runs
///        over several processes (mc/run/distributed_run.h), where rank 0 decides hit or miss
///        once for all: a second look-up on rank 0 alone could find an entry another program
///        just stored and leave the other processes waiting for a run that never starts.
CachedMcResult RunIntoMcCache(const McConfig& config, const std::string& cache_dir,
                              const McRunControl& control);

/// \brief The cached result of config, or a fresh run stored into the cache.
/// \param cache_dir created when missing
/// \throw as RunMcIntoDir; a corrupt entry is re-run, not an error
CachedMcResult RunOrLoadMc(const McConfig& config, const std::string& cache_dir,
                           const McRunControl& control);

}  // namespace sssval
