#include "fuzz/fuzz_target.h"

#include <stdexcept>

namespace sssval::fuzz {

std::vector<FuzzTarget>& Targets() {
    static std::vector<FuzzTarget> targets;  // constructed on first use, before registrars run
    return targets;
}

bool RunOne(const FuzzTarget& target, std::string_view data) {
    try {
        target.run(data);
        return true;
    } catch (const std::invalid_argument&) {
        return false;  // the expected answer to bad input
    }
}

}  // namespace sssval::fuzz
