// sssval: reference physics validator for subsurface scattering. See README.md.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

#include "cli/parse.h"
#include "cli/subcommands.h"
#include "core/bounded_read.h"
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
    add(&AddValidateRenderCommand);

    // An unknown first word is most likely a mistyped subcommand: name it and the nearest one
    // (CLI11 alone says "A subcommand is required").
    if (argc >= 2 && argv[1][0] != '-' && argv[1][0] != '\0') {
        std::vector<std::string> names;
        for (const auto& [sub, action] : commands) names.push_back(sub->get_name());
        const std::string word = argv[1];
        if (std::find(names.begin(), names.end(), word) == names.end()) {
            std::string list;
            for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
            std::fprintf(stderr,
                         "sssval: unknown subcommand '%s' (did you mean '%s'? one of: %s)\n",
                         sssval::EscapeForMessage(word).c_str(), NearestWord(word, names).c_str(),
                         list.c_str());
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "sssval: %s\n", sssval::EscapeForMessage(e.what()).c_str());
        return 2;
    }
    try {
        for (auto& [sub, action] : commands)
            if (sub->parsed()) return action();
    } catch (const UsageError& e) {
        std::fprintf(stderr, "sssval: %s\n", sssval::EscapeForMessage(e.what()).c_str());
        return 2;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "sssval: %s\n", sssval::EscapeForMessage(e.what()).c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sssval: error: %s\n", sssval::EscapeForMessage(e.what()).c_str());
        return 1;
    }
    return 2;
}
