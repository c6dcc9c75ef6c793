#pragma once
// The options that bring models from outside the library into a subcommand (issue 20):
//
//   --profile NAME=FILE[#MODEL]  a profile table (diffusion/external/table_model.h) as model
//                                NAME; #MODEL picks a column of an `sssval profile` file.
//                                Repeatable.
//   --plugin LIB                 a C plugin (include/sssval/plugin.h): every model it exports.
//                                Repeatable; SSSVAL_PLUGIN_PATH (':'-separated plugin files
//                                or folders of *.so) adds more.
//
// Every subcommand that takes --model/--models adds them with WithUserModels; the models are
// registered before the subcommand runs, so each takes them by name as a built-in row.

#include <CLI/CLI.hpp>

#include "cli/subcommands.h"

namespace sssval::cli {

/// \brief Adds --profile and --plugin to command and returns action preceded by registering
///        what they name (a bad table or plugin: UsageError naming the option, the file and
///        the line; exit status 2).
Action WithUserModels(CLI::App& command, Action action);

/// \brief The plugin files SSSVAL_PLUGIN_PATH names, in order (a folder: its *.so, sorted).
std::vector<std::string> PluginPathFiles();

}  // namespace sssval::cli
