#include "cli/processes.h"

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

}  // namespace sssval::cli
