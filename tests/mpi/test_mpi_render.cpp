// `mpirun -np N sssval render --method mc ...` (render/mc_render_run.h): every image layer and
// the summary are bitwise those of one process, for any rank and thread count, and a render
// cut under 2 ranks resumes under 1 to the uninterrupted image.
#include <catch2/catch.hpp>

#include "render/exr_io.h"
#include "tests/mpi/mpi_run.h"

using namespace sssval;
using namespace sssval::test;

namespace {

CliResult Run(const Scratch& scratch, int processes, std::vector<std::string> args) {
    // 7 x 5 pixels: the rows do not split evenly over 2 ranks; 5 spp: passes 1, 2, 4, 5.
    args.insert(args.end(), {"--width", "7", "--height", "5", "--quiet"});
    return WaitMc(scratch, Start(scratch, processes, args));
}

void CheckSameImage(const std::string& a, const std::string& b) {
    const render::ExrFile x = render::ReadExr(a + "/render.exr");
    const render::ExrFile y = render::ReadExr(b + "/render.exr");
    REQUIRE(x.image.Layers().size() == y.image.Layers().size());
    for (const render::AovLayer& layer : x.image.Layers()) {
        INFO(layer.name);
        REQUIRE(y.image.HasLayer(layer.name));
        CHECK(layer.mean == y.image.Layer(layer.name).mean);
        CHECK(layer.std_error == y.image.Layer(layer.name).std_error);
    }
    CHECK(WithoutLinesContaining(ReadText(a + "/summary.json"), "seconds") ==
          WithoutLinesContaining(ReadText(b + "/summary.json"), "seconds"));
}

}  // namespace

TEST_CASE("mpirun render --method mc: 1 process = 2 ranks = 2 ranks x 2 threads, bitwise",
          "[mpi][render]") {
    Scratch scratch;
    CliResult r =
        Run(scratch, 0,
            {"render", "skin-sphere", "--spp", "5", "--threads", "1", "--out", scratch / "one"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    r = Run(scratch, 2,
            {"render", "skin-sphere", "--spp", "5", "--threads", "1", "--out", scratch / "two"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CheckSameImage(scratch / "one", scratch / "two");
    r = Run(scratch, 2,
            {"render", "skin-sphere", "--spp", "5", "--threads", "2", "--out", scratch / "four"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CheckSameImage(scratch / "one", scratch / "four");
    // Cut at 3 spp under 2 ranks, resumed to 5 by one process.
    r = Run(scratch, 2, {"render", "skin-sphere", "--spp", "3", "--out", scratch / "cut"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    r = WaitMc(scratch,
               Start(scratch, 0, {"render", "--resume", scratch / "cut", "--spp", "5", "--quiet"}));
    INFO(r.err);
    REQUIRE(r.status == 0);
    CheckSameImage(scratch / "one", scratch / "cut");
}
