#include "python/medium_args.h"

#include <CLI/CLI.hpp>
#include <vector>

#include "cli/parse.h"

namespace sssval::python {

cli::NamedMedium ResolveMedium(const MediumArgs& args) {
    CLI::App app;
    cli::MediumOptions options;
    options.AddTo(app);
    std::vector<std::string> argv;
    auto add = [&](const char* option, const std::optional<double>& value) {
        // "--mua=-1": a negative value must not read as an option.
        if (value) argv.push_back(std::string(option) + "=" + cli::FormatNumber(*value));
    };
    add("--mua", args.mua);
    add("--mus", args.mus);
    add("--sigma-s-prime", args.sigma_s_prime);
    add("--g", args.g);
    add("--eta", args.eta);
    add("--thickness", args.thickness);
    add("--eta-below", args.eta_below);
    if (args.material) argv.push_back("--material=" + *args.material);
    std::reverse(argv.begin(), argv.end());  // CLI11 takes the arguments last first
    try {
        app.parse(argv);
    } catch (const CLI::ParseError& e) {
        throw cli::UsageError(e.what());
    }
    return options.ResolveSingle();
}

}  // namespace sssval::python
