#include "cli/model_auto.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "cli/parse.h"
#include "cli/subcommands.h"
#include "compare/model_selection.h"
#include "scene/scene_file.h"

namespace sssval::cli {
namespace fs = std::filesystem;

// The default table: in the working directory (the source tree, where make runs), else in the
// nearest ancestor of the executable's directory that has one (the source tree of any build
// directory inside it, e.g. build/sssval -> data/model_errors.json). A build directory outside
// the source tree needs --error-table, unless sssval is installed (then the installed data's).
std::string FindDefaultTable() {
    if (fs::exists(kDefaultTable)) return kDefaultTable;
    std::error_code error;
    const fs::path exe = fs::read_symlink("/proc/self/exe", error);
    if (!error)
        for (fs::path dir = exe.parent_path(); !dir.empty() && dir != dir.root_path();
             dir = dir.parent_path())
            if (fs::exists(dir / kDefaultTable)) return (dir / kDefaultTable).string();
    // An installed sssval: PREFIX/share/sssval/model_errors.json (scene::DataDirectory).
    const fs::path installed = fs::path(scene::DataDirectory()) / "model_errors.json";
    if (fs::exists(installed, error)) return installed.string();
    return kDefaultTable;
}

void ModelAutoOptions::AddTo(CLI::App& command) {
    const char* group = "Model selection (--model auto)";
    options_.push_back(command
                           .add_option("--max-error", max_error_,
                                       "with --model auto: the largest validated error accepted "
                                       "(required; no default)")
                           ->type_name("E")
                           ->group(group));
    std::string keys;
    for (const std::string& k : ErrorTableMetricKeys()) keys += (keys.empty() ? "" : ", ") + k;
    options_.push_back(command.add_option("--error-metric", metric_, "metric of E: " + keys)
                           ->capture_default_str()
                           ->type_name("NAME")
                           ->group(group));
    options_.push_back(command
                           .add_option("--light", light_,
                                       "light the profile must describe: total (all orders) or "
                                       "multiple (single scattering added separately)")
                           ->capture_default_str()
                           ->type_name("total|multiple")
                           ->group(group));
    options_.push_back(command
                           .add_option("--error-table", table_,
                                       std::string("sweep error table (default ") + kDefaultTable +
                                           " in the working directory, else in the source "
                                           "tree above the executable; made by make "
                                           "model-errors or sssval sweep --error-table)")
                           ->type_name("FILE")
                           ->group(group));
}

void ModelAutoOptions::RejectUnused() const {
    for (const CLI::Option* o : options_)
        if (o->count() > 0) throw UsageError(o->get_name(false, true) + ": only with --model auto");
}

std::vector<const ModelInfo*> ModelAutoOptions::Resolve(std::span<const NamedMedium> media,
                                                        double incidence_deg) {
    if (options_.empty() || options_[0]->count() == 0)
        throw UsageError("--max-error: required with --model auto");
    SelectionRequest request;
    request.max_error = ParseNumber("--max-error", max_error_);
    if (!(request.max_error >= 0))
        throw UsageError(DescribeBadValue("--max-error", max_error_, "must be >= 0"));
    const std::vector<std::string> keys = ErrorTableMetricKeys();
    if (std::find(keys.begin(), keys.end(), metric_) == keys.end())
        throw UsageError(DescribeBadValue("--error-metric", metric_, "unknown metric"));
    request.metric = metric_;
    if (light_ != "total" && light_ != "multiple")
        throw UsageError(DescribeBadValue("--light", light_, "must be total or multiple"));
    request.light = light_;
    request.incidence_deg = incidence_deg;
    const std::string path = table_.empty() ? FindDefaultTable() : table_;
    if (table_.empty() && !fs::exists(path))
        throw UsageError(std::string("--error-table: not given, and the default ") + kDefaultTable +
                         " is neither in the working directory nor above the executable "
                         "(scripts/model_errors.sh makes it)");
    const ErrorTable table = LoadErrorTable(path);  // JsonInputError names file and line

    std::vector<const ModelInfo*> chosen;
    std::string failures;
    provenance_.clear();
    for (const NamedMedium& medium : media) {
        const Selection selection = SelectModel(table, medium.params, request);
        const std::string text = selection.Describe();
        std::fprintf(stderr, "sssval: %s: %s", medium.label.c_str(), text.c_str());
        if (!selection.chosen) {
            failures += (failures.empty() ? "" : "; ") + medium.label +
                        ": no model has a validated " + metric_ + " <= " + max_error_;
            if (selection.closest && selection.closest->worst_error)
                failures += " (closest: " + selection.closest->row + ", " +
                            FormatNumber(*selection.closest->worst_error) + ")";
            else if (!selection.validated_region)
                failures += " (not validated here: " + selection.region_note + ")";
            continue;
        }
        provenance_.push_back(medium.label + " -> " + selection.chosen->row + " (worst " + metric_ +
                              " " + FormatNumber(*selection.chosen->worst_error) +
                              " <= " + max_error_ + " in " + path + ")");
        for (const ModelInfo* m : selection.ChosenModels())
            if (std::find(chosen.begin(), chosen.end(), m) == chosen.end()) chosen.push_back(m);
    }
    if (!failures.empty()) throw std::runtime_error(failures + "; nothing written");
    // In report order, whatever order the media chose them in.
    std::vector<const ModelInfo*> models;
    for (const ModelInfo& info : AllModels())
        if (std::find(chosen.begin(), chosen.end(), &info) != chosen.end()) models.push_back(&info);
    return models;
}

}  // namespace sssval::cli
