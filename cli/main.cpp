// sssval: reference physics validator for subsurface scattering. See README.md.
#include <cstdio>
#include <exception>
#include <vector>

#include "cli/subcommands.h"
#include "sssval/version.h"

int main(int argc, char** argv) {
    using namespace sssval::cli;
    CLI::App app{"sssval: Monte Carlo ground truth and analytic subsurface-scattering profiles"};
    app.set_version_flag("--version",
                         std::string(sssval::kVersion) + " (" + sssval::kGitRevision + ")");
    app.require_subcommand(1);

    std::vector<std::pair<CLI::App*, Action>> commands;
    auto add = [&](Action (*adder)(CLI::App&)) {
        const size_t before = app.get_subcommands({}).size();
        Action action = adder(app);
        commands.emplace_back(app.get_subcommands({})[before], std::move(action));
    };
    add(&AddProfileCommand);
    add(&AddMcCommand);
    add(&AddCompareCommand);
    add(&AddGateCommand);
    add(&AddSweepCommand);
    add(&AddBenchCommand);
    add(&AddRenderCommand);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "sssval: %s\n", e.what());
        return 2;
    }
    try {
        for (auto& [sub, action] : commands)
            if (sub->parsed()) return action();
    } catch (const UsageError& e) {
        std::fprintf(stderr, "sssval: %s\n", e.what());
        return 2;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "sssval: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sssval: error: %s\n", e.what());
        return 1;
    }
    return 2;
}
