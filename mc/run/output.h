#pragma once
// The output files of an `sssval mc` run (docs/design.md#file-contracts) and
// a reader for them, so that `sssval compare`, sweeps and gates can load an MC result.
//
//   DIR/summary.json  {"config": {...}, "photons": N, "seed": S, "wall_seconds": t,
//                      "events": E, "Rd": {"mean": m, "stderr": s}, "Rd_single", "Rd_multiple",
//                      "R_specular", "Tt", "A", "version", "git"} and more: "Rd_unscattered",
//                      "Rd_overflow", "Tt_unscattered", "Tt_single", "Tt_multiple",
//                      "Tt_overflow", "A_layers", "roulette_gain", "lost", "energy_sum",
//                      "specular_included", "partial", "stop", "units".
//   DIR/rd.csv        "# key: value" provenance, then
//                      r_lo,r_hi,r,rd,rd_stderr,rd_single,rd_single_stderr,rd_multiple,rd_multiple_stderr
//   DIR/tt.csv        slabs only: the same block, then
//                      r_lo,r_hi,r,tt,tt_stderr,tt_single,tt_single_stderr,tt_multiple,tt_multiple_stderr
//   DIR/rd_angle.csv, DIR/rd_xy.csv, DIR/rd_path.csv   only when those tallies are on;
//   DIR/a_z.csv, DIR/a_rz.csv (z_bins), DIR/rd_alpha.csv, DIR/rd_r_alpha.csv and for slabs
//   DIR/tt_alpha.csv, DIR/tt_r_alpha.csv (alpha_bins), each value with its *_stderr column.
//
// Every number is written in shortest round-trip form (std::to_chars), so the files are
// bitwise reproducible and read back exactly. The only field that differs between two runs of
// the same configuration, seed and photon count (any thread count, resumed or not) is
// "wall_seconds". Rd totals and Rd(r) exclude the first-surface specular reflection, which is
// R_specular; "Rd" includes the light beyond r_max ("Rd_overflow"), which is never binned.

#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mc/results.h"
#include "mc/run/config.h"

namespace sssval {

/// Why a run ended.
enum class McStopReason {
    kPhotons,        ///< the requested photon count was reached
    kTargetReached,  ///< every bin in the r range reached the target relative error
    kTimeLimit,      ///< the wall-clock limit was reached (the result is complete, not partial)
    kInterrupted,    ///< SIGINT or SIGTERM: the outputs are marked "partial": true
};

/// \return "photons" | "target_rel_error" | "time_limit" | "interrupted"
const char* ToString(McStopReason reason);

/// What the writers need from a run.
struct McRunRecord {
    McConfig config;
    mc::Results results;
    double wall_seconds = 0.0;  ///< all invocations of the run together (resumes add up)
    McStopReason stop_reason = McStopReason::kPhotons;
    /// Largest relative standard error of Rd(r) over the bins in the stop rule's r range
    /// (set when a target is set).
    std::optional<double> worst_rel_error;
};

/// \brief The summary.json object.
nlohmann::ordered_json McSummaryJson(const McRunRecord& record);
/// \brief The columns of rd.csv (q = "rd") or tt.csv (q = "tt"), in order: r_lo, r_hi, r, q,
///        q_stderr, q_single, q_single_stderr, q_multiple, q_multiple_stderr.
std::array<std::string, 9> McRadialColumns(const std::string& q);
/// \brief The rd.csv text.
std::string McRdCsv(const McRunRecord& record);
/// \brief The tt.csv text (for slabs; the columns of rd.csv with tt in place of rd).
std::string McTtCsv(const McRunRecord& record);

/// \brief Writes summary.json, rd.csv, tt.csv (slabs only) and the optional tallies into dir,
///        each atomically (temporary name, then rename). The directory must exist.
/// \throw std::runtime_error naming the file that could not be written
void WriteMcOutputs(const std::string& dir, const McRunRecord& record);

/// One radial bin read back from rd.csv or tt.csv (r in mm, values in mm^-2).
struct McRadialBin {
    double r_lo = 0.0, r_hi = 0.0, r = 0.0;
    mc::Estimate total, single, multiple;
};

/// An MC result directory read back.
struct McResultFile {
    std::string dir;
    McConfig config;                      ///< the resolved configuration of the run
    std::optional<OpticalParams> medium;  ///< the medium when the stack has one layer
    std::uint64_t photons = 0, seed = 0, events = 0;
    double wall_seconds = 0.0;
    bool partial = false;
    std::string stop_reason;
    // Totals, fractions of the incident power (Rd excludes R_specular).
    mc::Estimate rd, rd_single, rd_multiple, rd_unscattered, rd_overflow;
    mc::Estimate tt, tt_single, tt_multiple, tt_unscattered, tt_overflow;
    mc::Estimate r_specular, absorbed;
    std::vector<mc::Estimate> absorbed_per_layer;
    std::vector<McRadialBin> rd_bins;  ///< from rd.csv
    std::vector<McRadialBin> tt_bins;  ///< from tt.csv; empty for a semi-infinite stack
    nlohmann::json summary;            ///< the whole summary.json

    bool IsSlab() const { return !config.simulation.stack.IsSemiInfinite(); }
};

/// \brief Reads DIR/summary.json, DIR/rd.csv and (for slabs) DIR/tt.csv, checking that they
///        belong together (same seed and photon count) and that the columns are those of
///        docs/design.md#file-contracts.
/// \throw JsonInputError (a BadInput) "FILE:LINE: problem" naming the file and
///        line of the first problem
McResultFile LoadMcResult(const std::string& dir);

/// The Rd(x, y) map of a result directory (DIR/rd_xy.csv), when its run had the tally.
struct McXyMap {
    int bins = 0;                     ///< cells per side
    double half_width = 0.0;          ///< the map covers [-half_width, half_width]^2 (mm)
    std::vector<double> edges;        ///< bins + 1 edges (mm), for x and y alike
    std::vector<mc::Estimate> cells;  ///< [iy * bins + ix], mm^-2 per incident photon
    /// The multiply scattered part of cells, same indexing, when the run tallied it
    /// (tallies.xy_multiple; columns rd_multiple, rd_multiple_stderr); empty otherwise.
    std::vector<mc::Estimate> multiple;

    const mc::Estimate& At(int ix, int iy) const { return cells[iy * bins + ix]; }
};

/// \brief Reads DIR/rd_xy.csv of a result whose configuration has tallies.xy_bins > 0,
///        checking it belongs to the run (seed, photon count) and that its cells are those of
///        the configuration (count and edges, row order y-major as mc/run/output.cpp writes).
/// \throw JsonInputError "FILE:LINE: problem" naming the file and line of the first problem,
///        or naming rd_xy.csv when the run has no map
McXyMap LoadMcXyMap(const McResultFile& result);
/// \brief LoadMcXyMap on the CSV's text (path names it in messages).
McXyMap ParseMcXyMap(const McResultFile& result, const std::string& path,
                     const std::string& content);

/// The texts of a result directory's files, for ParseMcResult.
struct McResultTexts {
    std::string summary_json, rd_csv, tt_csv;
};

/// \brief LoadMcResult on texts already read (dir names the files in messages); the entry
///        point of the fuzz target (fuzz/). tt.csv comes from read_tt_csv when given, else
///        from texts.tt_csv, and is used only for a slab.
McResultFile ParseMcResult(const std::string& dir, const McResultTexts& texts,
                           const std::function<std::string()>& read_tt_csv = {});

}  // namespace sssval
