// `sssval bench`: throughput and speed-versus-error studies (docs/design.md#the-command-line), a
// group of
// sub-subcommands, one per file:
//   sssval bench speed-error   cli/bench_speed_error.cpp (issue 4, section 3)
// To add one (e.g. `sssval bench mc`, the Monte Carlo throughput benchmark of issue 3): write
// `Action AddBenchXxxCommand(CLI::App& bench)` in cli/bench_xxx.cpp, declare it in
// subcommands.h, and append it to kBenchCommands below.
#include <utility>
#include <vector>

#include "cli/subcommands.h"

namespace sssval::cli {

Action AddBenchCommand(CLI::App& app) {
    CLI::App* bench = app.add_subcommand("bench", "Throughput and speed-versus-error studies");
    bench->require_subcommand(1);
    static constexpr Action (*kBenchCommands[])(CLI::App&) = {
        &AddBenchSpeedErrorCommand,
    };
    std::vector<std::pair<CLI::App*, Action>> commands;
    for (const auto add : kBenchCommands) {
        const std::size_t before = bench->get_subcommands({}).size();
        Action action = add(*bench);
        commands.emplace_back(bench->get_subcommands({})[before], std::move(action));
    }
    return [commands] {
        for (const auto& [sub, action] : commands)
            if (sub->parsed()) return action();
        return 2;  // unreachable: CLI11 requires one sub-subcommand
    };
}

}  // namespace sssval::cli
