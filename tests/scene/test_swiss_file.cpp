// The S(wi)SS material of scene files (scene/swiss_file.h): the built-in swiss-sphere read back,
// its canonical form stable, the glossiness mapping, and bad keys located.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "core/json_locate.h"
#include "core/materials.h"
#include "scene/scene_file.h"
#include "scene/swiss_file.h"

namespace sssval::scene {

TEST_CASE("swiss-sphere: layers, lobes and the physical medium", "[scene][swiss]") {
    const Scene s = ReadScene("swiss-sphere");
    REQUIRE(s.objects.size() == 1);
    const Object& o = s.objects[0];
    REQUIRE(o.swiss);
    REQUIRE(o.translucent);
    const SwissSpec& m = *o.swiss;
    CHECK(m.layers[0].model == "qd");
    CHECK(m.layers[0].weight == 0.6);
    CHECK(m.layers[1].model == "dipole");
    CHECK(m.layers[2].weight == 0.3);
    const MeasuredMaterial& skin = FindMaterial("skin1");
    CHECK(PerChannel(m.layers[0].media, &Medium::sigma_a) == skin.sigma_a);
    CHECK(PerChannel(o.translucent->channels, &Medium::sigma_a) ==
          skin.sigma_a);  // the MC renders the top layer's medium
    CHECK(o.translucent->Eta() == 1.4);
    CHECK(m.layers[1].media[0].sigma_s > 0.0);  // the artist inversion ran
    CHECK(m.lobes[0].exponent == 80.0);
    CHECK(m.lobes[1].exponent == Approx(std::pow(10.0, 1.2) - 1.0).epsilon(1e-15));
    CHECK_FALSE(m.blend_add);
    CHECK_FALSE(m.additive);
    // The canonical source parses to the same scene.
    const Scene again = ParseScene(s.source, "canonical");
    CHECK(again.source == s.source);
    REQUIRE(again.objects[0].swiss);
    CHECK(PerChannel(again.objects[0].swiss->layers[1].media, &Medium::sigma_s) ==
          PerChannel(m.layers[1].media, &Medium::sigma_s));
}

TEST_CASE("glossiness maps to the Phong exponent 10^(3 G) - 1", "[scene][swiss]") {
    CHECK(GlossinessToExponent(0.0) == 0.0);
    CHECK(GlossinessToExponent(1.0) == Approx(999.0).epsilon(1e-14));
}

TEST_CASE("bad S(wi)SS keys name the line and the key", "[scene][swiss]") {
    const std::string base =
        R"({"camera": {"position": [0, 0, 60], "look_at": [0, 0, 0], "fov_deg": 25,
             "width": 8, "height": 8},
  "objects": [{"shape": {"type": "sphere", "radius": 10},
    "material": {"type": "swiss", "top": {"mua": 0.1, "mus": 1}, LATER}}]})";
    struct Case {
        std::string later, key;
    };
    const Case cases[] = {
        {R"("blend": "over")", "objects[0].material.blend"},
        {R"("layering": 1)", "objects[0].material.layering"},
        {R"("middle": {"mua": 0.1})", "objects[0].material.middle.mus"},
        {R"("middle": {"preset": "skin1", "mua": 1, "mus": 1})", "objects[0].material.middle"},
        {R"("middle": {"preset": "skin9"})", "objects[0].material.middle.preset"},
        {R"("middle": {"preset": 1})", "objects[0].material.middle.preset"},
        {R"("bottom": {"mua": 0.1, "mus": 1, "weight": -1})", "objects[0].material.bottom.weight"},
        {R"("specular": [{"exponent": 10, "glossiness": 0.5}])",
         "objects[0].material.specular[0].glossiness"},
        {R"("specular": [{}, {}, {}])", "objects[0].material.specular"},
        {R"("diffuse": {"colour": 1})", "objects[0].material.diffuse"},
        {R"("ior": 0)", "objects[0].material.ior"},
        {R"("shine": 1)", "objects[0].material"},
        {R"("middle": {"mua": 0.1, "mus": 1, "model": "qd", "thickness": "bogus"})",
         "objects[0].material.middle.thickness"},
        {R"("middle": {"mua": 0.1, "mus": 1, "model": "bd", "thickness": "auto"})",
         "objects[0].material.middle.thickness"},
        // The layer's medium as a whole (Medium's checks), at the layer.
        {R"("middle": {"mua": 0.1, "mus": [1, 1, 2e6]})",
         "objects[0].material.middle': channel B: "
         "sigma_a + sigma_s = 2000000.1000000001: must be <= 1e+06"},
    };
    for (const Case& c : cases) {
        std::string text = base;
        text.replace(text.find("LATER"), 5, c.later);
        INFO(c.later);
        try {
            ParseScene(text, "s.json");
            FAIL("no error");
        } catch (const std::invalid_argument& e) {
            const std::string message = e.what();
            INFO(message);
            CHECK(message.rfind("s.json:4: key '" + c.key, 0) == 0);
            CHECK(message.find('\n') == std::string::npos);
        }
    }
}

}  // namespace sssval::scene

namespace sssval::scene {

TEST_CASE("a swiss layer's thickness may be \"auto\" (slab models only)", "[scene][swiss]") {
    const std::string text =
        R"({"camera": {"position": [0, 0, 60], "look_at": [0, 0, 0], "fov_deg": 25,
             "width": 8, "height": 8},
  "objects": [{"shape": {"type": "sphere", "radius": 10},
    "material": {"type": "swiss", "top": {"mua": 0.1, "mus": 1, "model": "qd",
                                          "thickness": "auto"},
                 "middle": {"mua": 0.1, "mus": 1, "model": "qd", "thickness": 2}}}]})";
    const Scene s = ParseScene(text, "s.json");
    const SwissSpec& m = *s.objects[0].swiss;
    CHECK(m.layers[0].auto_thickness);
    CHECK(m.layers[0].thickness == kInfinity);
    CHECK_FALSE(m.layers[1].auto_thickness);
    CHECK(m.layers[1].thickness == 2.0);
}

}  // namespace sssval::scene
