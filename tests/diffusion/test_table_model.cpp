// diffusion/external/table_model: a profile table as a model. Interpolation error against a
// built-in model tabulated densely, the not-defined region beyond the radii, the totals, the
// medium check, the normalisation, both layouts (its own and `sssval profile`'s), and bad
// tables (each one line naming the file, the line and the key).
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "core/fresnel.h"
#include "diffusion/external/table_model.h"
#include "diffusion/profile.h"

using namespace sssval;

namespace {

// skin1, red channel (Jensen 2001): sigma_a 0.032, sigma_s' 0.74 mm^-1, eta 1.3.
OpticalParams Skin1Red() {
    return OpticalParams{0.032, 0.74, 0.0, 1.3, kInfinity, std::nullopt};
}

std::string MediumHeader(const OpticalParams& p) {
    std::ostringstream out;
    out.precision(17);
    out << "# mua: " << p.sigma_a << "\n# mus: " << p.sigma_s << "\n# g: " << p.g
        << "\n# eta: " << p.eta << "\n";
    return out.str();
}

// A table of a built-in model: `per_decade` radii per decade from r_min to r_max (mm).
std::string TableOf(const std::string& model, const OpticalParams& p, double r_min, double r_max,
                    int per_decade, const std::string& extra_header = "") {
    const auto profile = MakeProfile(model, p);
    std::ostringstream out;
    out.precision(17);
    out << "# light: multiple\n# normalisation: entered\n# units: mm\n# source: test\n"
        << MediumHeader(p) << extra_header << "r,R\n";
    const int n = static_cast<int>(std::ceil(std::log10(r_max / r_min) * per_decade));
    for (int i = 0; i <= n; ++i) {
        const double r = r_min * std::pow(10.0, static_cast<double>(i) / per_decade);
        out << r << "," << profile->Reflectance(r).value << "\n";
    }
    return out.str();
}

std::shared_ptr<const ProfileTable> Parse(const std::string& text) {
    return std::make_shared<const ProfileTable>(ParseProfileTable(text, "t.csv"));
}

// The message of the InputError that parsing text throws ("" if it parses).
std::string ParseError(const std::string& text) {
    try {
        ParseProfileTable(text, "t.csv");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

const std::string kHeader =
    "# light: multiple\n# normalisation: entered\n# units: mm\n# mua: 0.032\n# mus: 0.74\n"
    "# eta: 1.3\n";

}  // namespace

TEST_CASE("table model: 50 radii per decade interpolate bd within 1e-4", "[table_model]") {
    // The stated accuracy (docs/profile_tables.md): monotone cubic in (ln r, ln R) with 50
    // radii per decade, checked halfway (in ln r) between the radii from 0.01 to 50 mean free
    // paths, where R falls over ten orders of magnitude.
    const OpticalParams p = Skin1Red();
    const double mfp = p.MeanFreePath();
    const auto table = Parse(TableOf("bd", p, 0.01 * mfp, 50 * mfp, 50));
    const auto from_table = MakeTableProfile(table, p);
    const auto exact = MakeProfile("bd", p);
    double worst = 0.0, worst_r = 0.0;
    const std::vector<double>& r = table->channels[0].r;
    for (size_t i = 0; i + 1 < r.size(); ++i)
        for (double s : {0.25, 0.5, 0.75}) {
            const double x = std::exp(std::log(r[i]) * (1 - s) + std::log(r[i + 1]) * s);
            const Evaluation e = from_table->Reflectance(x);
            CHECK(e.flags == kValid);
            const double error = std::abs(e.value / exact->Reflectance(x).value - 1.0);
            if (error > worst) {
                worst = error;
                worst_r = x;
            }
        }
    INFO("largest relative interpolation error " << worst << " at r = " << worst_r / mfp << " mfp");
    CHECK(worst < 1e-4);
    CHECK(worst > 0.0);  // an interpolant, not the model itself
    // At the radii themselves: the table's numbers (to the rounding of exp(ln R)).
    CHECK(from_table->Reflectance(r[7]).value ==
          Approx(table->channels[0].reflectance[7]).epsilon(1e-14));
}

TEST_CASE("table model: beyond the radii nothing is defined; totals", "[table_model]") {
    const OpticalParams p = Skin1Red();
    const double mfp = p.MeanFreePath();
    const auto table = Parse(TableOf("bd", p, 1e-4 * mfp, 200 * mfp, 50));
    const auto profile = MakeTableProfile(table, p);
    for (double r : {0.0, 0.5e-4 * mfp, 300 * mfp, 1e9}) {
        const Evaluation e = profile->Reflectance(r);
        CHECK(e.value == 0.0);
        CHECK(e.flags == kOutsideTable);
    }
    CHECK(profile->Transmittance(1.0).flags == kNotDefined);  // no T column
    // The integral over the table's radii misses the light inside 1e-4 mfp and beyond 200 mfp:
    // flagged, and within 1e-5 of bd's closed-form total.
    const Evaluation total = profile->TotalReflectance();
    CHECK(total.flags == kTruncatedTotal);
    CHECK(total.value == Approx(MakeProfile("bd", p)->TotalReflectance().value).epsilon(1e-5));
    // A total the author gives is used as given, unflagged.
    const auto given = Parse(TableOf("bd", p, 0.1, 10, 20, "# total_R: 0.25\n"));
    const Evaluation stated = MakeTableProfile(given, p)->TotalReflectance();
    CHECK(stated.value == 0.25);
    CHECK(stated.flags == kValid);
}

TEST_CASE("table model: a table describes one medium", "[table_model]") {
    const OpticalParams p = Skin1Red();
    const auto table = Parse(TableOf("dipole", p, 0.1, 10, 20));
    CHECK_NOTHROW(MakeTableProfile(table, p));
    // Within the tolerance (1e-4 relative): the same medium.
    OpticalParams close = p;
    close.sigma_a *= 1.00005;
    CHECK_NOTHROW(MakeTableProfile(table, close));
    OpticalParams other = p;
    other.sigma_a = 0.05;
    try {
        MakeTableProfile(table, other);
        FAIL("a table of another medium was accepted");
    } catch (const InputError& e) {
        CHECK(e.file() == "t.csv");
        CHECK(e.key() == "mua");
        CHECK(e.line() == 5);  // "# mua: ..." after four header lines
        CHECK(std::string(e.what()).find("0.032") != std::string::npos);
        CHECK(std::string(e.what()).find("0.05") != std::string::npos);
    }
    OpticalParams slab = p;
    slab.thickness = 2.0;
    CHECK_THROWS_AS(MakeTableProfile(table, slab), InputError);
    OpticalParams forward = p;
    forward.g = 0.9;
    forward.sigma_s = 7.4;  // the same sigma_s', another phase function: another medium
    CHECK_THROWS_AS(MakeTableProfile(table, forward), InputError);
}

TEST_CASE("table model: channels, per incident photon, T columns", "[table_model]") {
    const std::string text =
        "# light: total\n# normalisation: incident\n# units: mm\n# channels: red,green\n"
        "# mua: 0.032,0.17\n# mus: 0.74,0.88\n# eta: 1.3\n# thickness: 2\n"
        "r,R_red,R_green,T_red,T_green\n0.1,1,2,0.5,0.25\n1,0.5,1,0.25,0.125\n";
    const auto table = Parse(text);
    REQUIRE(table->channels.size() == 2);
    CHECK(table->part == LightPart::kTotal);
    OpticalParams green{0.17, 0.88, 0.0, 1.3, 2.0, std::nullopt};
    const auto profile = MakeTableProfile(table, green);  // picks the green channel
    const double entry = 1.0 - FresnelReflectance(1.0, 1.0 / 1.3);
    CHECK(profile->Reflectance(0.1).value == Approx(2.0 / entry).epsilon(1e-14));
    CHECK(profile->Transmittance(1.0).value == Approx(0.125 / entry).epsilon(1e-14));
    // Between two radii: the straight line in (ln r, ln R), a power law.
    CHECK(profile->Reflectance(std::sqrt(0.1)).value ==
          Approx(std::sqrt(2.0) / entry).epsilon(1e-13));
}

TEST_CASE("table model: an sssval profile file is a table (the round trip)", "[table_model]") {
    // The layout `sssval profile --out` writes (cli/profile.cpp), two models, T and totals.
    const std::string text =
        "# program: sssval profile\n# version: 0.1.0\n# models: qd,multipole\n"
        "# model[qd]: quantized diffusion; light: multiple; slabs: yes\n"
        "# model[multipole]: classical multipole; light: multiple; slabs: yes\n# media: 1\n"
        "# medium[0]: custom\n"
        "# medium[0].params: sigma_a=0.1 sigma_s=2 g=0 eta=1.3 thickness=5 eta_below=1.3 "
        "(mm^-1, mm)\n"
        "r,qd,multipole,t_qd,t_multipole,qd_flags,multipole_flags,t_qd_flags,t_multipole_flags\n"
        "0.5,0.1,0.2,0.01,0.02,ok,ok,ok,ok\n1,0.05,0.1,0.005,0.01,ok,near-field-unreliable,ok,ok\n"
        "total,0.3,0.4,0.03,0.04,ok,ok,ok,ok\n";
    CHECK(ParseError(text).find("name the column as NAME=t.csv#MODEL") != std::string::npos);
    const auto table =
        std::make_shared<const ProfileTable>(ParseProfileTable(text, "t.csv", "multipole"));
    const OpticalParams p{0.1, 2.0, 0.0, 1.3, 5.0, 1.3};
    const auto profile = MakeTableProfile(table, p);
    CHECK(profile->Reflectance(0.5).value == Approx(0.2).epsilon(1e-14));
    CHECK(profile->Transmittance(1.0).value == Approx(0.01).epsilon(1e-14));
    CHECK(profile->TotalReflectance().value == 0.4);
    CHECK(profile->TotalTransmittance().value == 0.04);
    // The source's flags stay with its values.
    CHECK(profile->Reflectance(0.5).flags == kNearFieldUnreliable);
    CHECK_THROWS_AS(ParseProfileTable(text, "t.csv", "bd"), InputError);
}

TEST_CASE("table model: bad tables name the file, the line and the key", "[table_model]") {
    const std::string rows = "r,R\n0.1,2\n1,1\n";
    CHECK(ParseError(kHeader + rows).empty());
    struct Case {
        std::string text, expected;
    };
    const Case cases[] = {
        {"# normalisation: entered\n# units: mm\n# mua: 1\n# mus: 1\n" + rows,
         "t.csv: key 'light': missing"},
        {"# light: some\n# normalisation: entered\n# units: mm\n# mua: 1\n# mus: 1\n" + rows,
         "t.csv:1: key 'light': 'some' must be multiple, single or total"},
        {"# light: multiple\n# normalisation: entered\n# units: cm\n# mua: 1\n# mus: 1\n" + rows,
         "t.csv:3: key 'units': 'cm': must be mm"},
        {"# light: multiple\n# units: mm\n# mua: 1\n# mus: 1\n" + rows,
         "t.csv: key 'normalization': missing"},
        {"# light: multiple\n# normalisation: entered\n# units: mm\n# mus: 1\n" + rows,
         "t.csv: key 'mua': missing"},
        {kHeader + "# mua: 3\n" + rows, "t.csv:7: key 'mua': given twice (first on line 4)"},
        {"# light: multiple\n# normalisation: entered\n# units: mm\n# mua: -1\n# mus: 1\n" + rows,
         "t.csv:4: the medium: sigma_a"},
        {kHeader + "r,R,X\n0.1,2,3\n1,1,3\n", "t.csv:7: key 'X': unknown column"},
        {kHeader + "x,R\n0.1,2\n1,1\n", "t.csv:7: key 'x': the first column must be r"},
        {kHeader + "r,R\n0.1,2\n", "a table needs at least two radii"},
        {kHeader + "r,R\n0.1,2\n0.1,1\n", "t.csv:9: key 'r': radii must be strictly increasing"},
        {kHeader + "r,R\n0,2\n1,1\n", "t.csv:8: key 'r': radius 0 must be > 0"},
        {kHeader + "r,R\n0.1,2\n1,0\n", "t.csv:9: key 'R': value 0 must be > 0"},
        {kHeader + "r,R\n0.1,2\n1,nan\n", "t.csv:9: key 'R': 'nan' is not a finite number"},
        {kHeader + "r,R\n0.1,2\n1,1e999\n", "t.csv:9: key 'R': '1e999' is not a finite number"},
        {kHeader + "r,R\n0.1,2\n1,1,3\n", "t.csv:9: 3 cells where the header has 2"},
        {kHeader + "r,R\n0.1,2\n1,\n", "t.csv:9: key 'R': '' is not a finite number"},
        {kHeader + "# channels: a,b\n# total_R: 1\nr,R_a\n0.1,2\n1,1\n",
         "t.csv:9: key 'R_b': column missing"},
        {kHeader + "# mus: 1,2,3\n" + rows, "given twice"},
        {kHeader + "# channels: a,b\n# g: 0,0,0\nr,R_a,R_b\n0.1,2,2\n1,1,1\n",
         "t.csv:8: key 'g': 3 values for 2 channels"},
        {kHeader + "# format: sssval-profile-table 2\n" + rows,
         "t.csv:7: key 'format': 'sssval-profile-table 2': this reader knows"},
        {kHeader, "t.csv: no column header and no rows"},
    };
    for (const Case& c : cases) {
        INFO(c.text);
        CHECK_THAT(ParseError(c.text), Catch::Contains(c.expected));
    }
}

TEST_CASE("table model: registered by NAME=FILE, named once", "[table_model]") {
    CHECK_THROWS_WITH(RegisterTableModel("nofile"), Catch::Contains("expected NAME=FILE"));
    CHECK_THROWS_WITH(RegisterTableModel("=x.csv"), Catch::Contains("expected NAME=FILE"));
    CHECK_THROWS_WITH(RegisterTableModel("bd+ss=x.csv"), Catch::Contains("only letters"));
    CHECK_THROWS_WITH(RegisterTableModel("all=x.csv"), Catch::Contains("reserved"));
    CHECK_THROWS_WITH(RegisterTableModel("mine=/nonexistent/x.csv"),
                      Catch::Contains("/nonexistent/x.csv"));
    // A registered table is a model like the others, and a built-in name is never taken.
    const auto table = Parse(TableOf("dipole", Skin1Red(), 0.1, 10, 20));
    RegisterModel(TableModelInfo("mine", table));
    const ModelInfo* info = FindModel("mine");
    REQUIRE(info != nullptr);
    CHECK(!info->IsBuiltIn());
    CHECK(info->content_key == table->digest);
    CHECK(MakeProfile("mine", Skin1Red())->Reflectance(1.0).value ==
          Approx(MakeProfile("dipole", Skin1Red())->Reflectance(1.0).value).epsilon(1e-6));
    // The same table again is the same model; another table under the name is refused.
    CHECK_NOTHROW(RegisterModel(TableModelInfo("mine", table)));
    const auto other = Parse(TableOf("bd", Skin1Red(), 0.1, 10, 20));
    CHECK_THROWS_WITH(RegisterModel(TableModelInfo("mine", other)), Catch::Contains("given twice"));
    CHECK_THROWS_WITH(RegisterModel(TableModelInfo("dipole", table)), Catch::Contains("built-in"));
    CHECK(UnregisterModel("mine"));
    CHECK(FindModel("mine") == nullptr);
    CHECK(!UnregisterModel("dipole"));
}
