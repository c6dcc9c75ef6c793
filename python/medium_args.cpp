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
    for (const NumericMediumKeyword& k : kNumericMediumKeywords) {
        // "--mua=-1": a negative value must not read as an option.
        const std::optional<double>& value = args.*k.member;
        if (value) argv.push_back(std::string(k.option) + "=" + cli::FormatNumber(*value));
    }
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
