#include "cli/processes.h"

#include <stdexcept>

#include "cli/subcommands.h"

namespace sssval::cli {
namespace {

const ProcessGroup* g_processes = nullptr;

}  // namespace

const ProcessGroup& Processes() {
    return g_processes != nullptr ? *g_processes : SingleProcess();
}

void SetProcesses(const ProcessGroup& group) {
    g_processes = &group;
}

void AgreeOnSetup(const std::exception_ptr& error) {
    int status = 1;
    if (error) {
        try {
            std::rethrow_exception(error);
        } catch (const UsageError&) {
            status = 2;
        } catch (const std::invalid_argument&) {
            status = 2;
        } catch (...) {
        }
    }
    AgreeOnFailure(Processes(), error, status);
}

}  // namespace sssval::cli
