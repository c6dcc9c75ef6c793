// A program outside sssval that uses its installed libraries (issue 25): the better dipole's
// Rd(r) of skin1's red channel, through `find_package(sssval CONFIG)` and `sssval::diffusion`
// (or pkg-config's `sssval`). tests: scripts/test_install.sh builds it against an installed
// prefix and compares its numbers with the installed `sssval profile --model bd`.
#include <cstdio>

#include "core/materials.h"
#include "diffusion/profile.h"

int main() {
    const sssval::OpticalParams skin1_red =
        sssval::FindMaterial("skin1").Params(sssval::Channel::kRed);
    const auto bd = sssval::MakeProfile("bd", skin1_red);
    for (const double r : {0.1, 1.0, 3.0}) {
        // %.17g: every double printed in a form that reads back to itself, as sssval's CSVs.
        std::printf("%g,%.17g\n", r, bd->Reflectance(r).value);
    }
    return 0;
}
