#pragma once
// `--model auto --max-error E` for subcommands that evaluate models (`sssval profile`,
// `sssval compare --models auto`; a swiss layer's "model": "auto" in cli/swiss_auto.h): picks
// per medium and incidence angle the cheapest report row whose validated error is <= E from the
// stored sweep results (compare/model_selection.h), prints the choice with its evidence on
// stderr, and hands back the registry models to evaluate.
//
// Options (added by AddTo):
//   --max-error E          bound on the validated error (required with --model auto)
//   --error-metric NAME    metric of the error table (default l1: r-weighted relative L1 of
//                          2 pi r Rd over the table's range, 0.1-20 mfp)
//   --light total|multiple which light the profile must describe (default total: rows compared
//                          against all scattering orders, e.g. "bd+ss")
//   --error-table FILE     the table (default data/model_errors.json: in the working directory,
//                          else in the nearest ancestor of the executable's directory holding
//                          one, i.e. the source tree of a build directory inside it)

#include <CLI/CLI.hpp>
#include <span>
#include <string>
#include <vector>

#include "cli/medium_options.h"
#include "diffusion/profile.h"

namespace sssval::cli {

inline constexpr const char* kDefaultTable = "data/model_errors.json";

/// \brief The default error table: kDefaultTable in the working directory, else in the nearest
///        ancestor of the executable's directory holding one; kDefaultTable when neither has it.
std::string FindDefaultTable();

class ModelAutoOptions {
  public:
    void AddTo(CLI::App& command);

    /// \brief Throws UsageError when an auto option was given without --model auto.
    void RejectUnused() const;

    /// \brief The models to evaluate for all media (union, registry order); prints each
    ///        medium's choice and evidence on stderr.
    /// \throws UsageError for bad options or table (naming them); std::runtime_error (exit 1)
    ///         when no model qualifies for a medium (the message names the closest)
    /// \param incidence_deg the case's incidence angle (degrees, [0, 90)): the choice is made
    ///        from the table's cases bracketing it (compare/model_selection.h)
    std::vector<const ModelInfo*> Resolve(std::span<const NamedMedium> media,
                                          double incidence_deg = 0.0);

    /// \brief One provenance line per medium ("skin1:R -> bd+ss, l1 0.021 <= 0.05 ...").
    const std::vector<std::string>& ProvenanceLines() const { return provenance_; }

  private:
    std::string max_error_, metric_ = "l1", light_ = "total", table_;
    std::vector<CLI::Option*> options_;
    std::vector<std::string> provenance_;
};

}  // namespace sssval::cli
