// `sssval compare` end to end: the MC cache (miss, hit, a different key, --no-cache), the
// output files, and bad options (exit status 2, one line naming the option, nothing written).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/results_version.h"

namespace fs = std::filesystem;

namespace {

struct CliResult {
    int status = -1;
    std::string out, err;
};

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// A fresh scratch directory per test case, removed afterwards.
struct Scratch {
    fs::path dir;
    Scratch() {
        static int counter = 0;
        dir = fs::temp_directory_path() /
              ("sssval-test-compare-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Scratch() { fs::remove_all(dir); }
};

CliResult Run(const Scratch& scratch, const std::string& args) {
    const fs::path out = scratch.dir / "stdout.txt", err = scratch.dir / "stderr.txt";
    const std::string command = std::string("'") + SSSVAL_CLI + "' compare " + args + " >'" +
                                out.string() + "' 2>'" + err.string() + "'";
    const int raw = std::system(command.c_str());
    CliResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    return r;
}

// The rows of a summary.json without their (timing-dependent) model evaluation times.
nlohmann::json Rows(const nlohmann::json& summary) {
    nlohmann::json rows = summary["media"][0]["rows"];
    for (auto& row : rows) row.erase("model_seconds");
    return rows;
}

int CountEntries(const fs::path& dir) {
    if (!fs::exists(dir)) return 0;
    int n = 0;
    for (const auto& entry : fs::directory_iterator(dir)) n += entry.is_directory() ? 1 : 0;
    return n;
}

// The data rows of errors.csv (the provenance block says whether the cache was used).
std::string DataRows(const fs::path& csv) {
    std::istringstream in(ReadFile(csv));
    std::string line, rows;
    while (std::getline(in, line))
        if (!line.empty() && line[0] != '#') rows += line + '\n';
    return rows;
}

// A small, quick medium: 20000 photons in 30 log bins and two models, which give four rows
// (bd, bd+ss, bd@total, ss).
const std::string kMedium =
    "--mua 0.05 --mus 1 --eta 1.3 --photons 20000 --bins 30 --models bd,ss --no-plots --quiet";

}  // namespace

TEST_CASE("compare runs the MC once, then reuses the cached result", "[cli][compare]") {
    Scratch s;
    const std::string cache = "--cache-dir '" + (s.dir / "cache").string() + "'";
    const CliResult first =
        Run(s, kMedium + " " + cache + " --out '" + (s.dir / "a").string() + "'");
    INFO(first.err);
    REQUIRE(first.status == 0);
    CHECK(CountEntries(s.dir / "cache") == 1);
    for (const char* file : {"report.md", "errors.csv", "summary.json"})
        CHECK(fs::exists(s.dir / "a" / file));
    const auto summary_a = nlohmann::json::parse(ReadFile(s.dir / "a" / "summary.json"));
    CHECK(summary_a["media"][0]["mc"]["from_cache"] == false);
    CHECK(summary_a["media"][0]["mc"]["photons"] == 20000);
    // Rows of bd and ss: bd (vs multiple), bd+ss and bd@total (vs total), ss (vs single).
    REQUIRE(summary_a["media"][0]["rows"].size() == 4);
    CHECK(summary_a["media"][0]["rows"][1]["id"] == "bd+ss");
    CHECK(summary_a["media"][0]["rows"][1]["mc_tally"] == "total");
    CHECK(first.out.find("bd+ss") != std::string::npos);  // the printed table

    const CliResult second =
        Run(s, kMedium + " " + cache + " --out '" + (s.dir / "b").string() + "'");
    INFO(second.err);
    REQUIRE(second.status == 0);
    CHECK(CountEntries(s.dir / "cache") == 1);
    const auto summary_b = nlohmann::json::parse(ReadFile(s.dir / "b" / "summary.json"));
    CHECK(summary_b["media"][0]["mc"]["from_cache"] == true);
    // The cached result is the same result: every number of the comparison is identical.
    CHECK(DataRows(s.dir / "a" / "errors.csv") == DataRows(s.dir / "b" / "errors.csv"));
    CHECK(Rows(summary_a) == Rows(summary_b));

    // A damaged entry is a miss: it is run again and replaced, with the same numbers.
    for (const auto& entry : fs::directory_iterator(s.dir / "cache"))
        std::ofstream(entry.path() / "rd.csv") << "r_lo,r_hi\n";
    const CliResult repaired =
        Run(s, kMedium + " " + cache + " --out '" + (s.dir / "b2").string() + "'");
    REQUIRE(repaired.status == 0);
    const auto summary_b2 = nlohmann::json::parse(ReadFile(s.dir / "b2" / "summary.json"));
    CHECK(summary_b2["media"][0]["mc"]["from_cache"] == false);
    CHECK(CountEntries(s.dir / "cache") == 1);
    CHECK(Rows(summary_b2) == Rows(summary_a));

    // An entry made under another results version (core/results_version.h: a build whose
    // Monte Carlo results differ) is a miss.
    for (const auto& entry : fs::directory_iterator(s.dir / "cache")) {
        auto key = nlohmann::json::parse(ReadFile(entry.path() / "cache_key.json"));
        REQUIRE(key["mc_results_version"].is_number_integer());
        CHECK(key["mc_results_version"] == sssval::kMcResultsVersion);
        key["mc_results_version"] = sssval::kMcResultsVersion - 1;
        std::ofstream(entry.path() / "cache_key.json") << key.dump(2) << "\n";
    }
    const CliResult rebuilt =
        Run(s, kMedium + " " + cache + " --out '" + (s.dir / "b3").string() + "'");
    REQUIRE(rebuilt.status == 0);
    const auto summary_b3 = nlohmann::json::parse(ReadFile(s.dir / "b3" / "summary.json"));
    CHECK(summary_b3["media"][0]["mc"]["from_cache"] == false);
    CHECK(CountEntries(s.dir / "cache") == 1);

    // A different seed is a different key: a miss and a second entry.
    const CliResult other =
        Run(s, kMedium + " --seed 2 " + cache + " --out '" + (s.dir / "c").string() + "'");
    REQUIRE(other.status == 0);
    CHECK(CountEntries(s.dir / "cache") == 2);
    const auto summary_c = nlohmann::json::parse(ReadFile(s.dir / "c" / "summary.json"));
    CHECK(summary_c["media"][0]["mc"]["from_cache"] == false);
    CHECK(summary_c["media"][0]["mc"]["seed"] == 2);

    // --no-cache runs again, keeps the result beside the report and leaves the cache alone.
    const CliResult forced =
        Run(s, kMedium + " --no-cache " + cache + " --out '" + (s.dir / "d").string() + "'");
    REQUIRE(forced.status == 0);
    CHECK(CountEntries(s.dir / "cache") == 2);
    CHECK(fs::exists(s.dir / "d" / "mc_custom" / "summary.json"));
    const auto summary_d = nlohmann::json::parse(ReadFile(s.dir / "d" / "summary.json"));
    CHECK(summary_d["media"][0]["mc"]["from_cache"] == false);
    CHECK(DataRows(s.dir / "a" / "errors.csv") == DataRows(s.dir / "d" / "errors.csv"));

    // --mc reads a result directory: the same comparison again.
    const CliResult from_dir =
        Run(s, "--mc '" + (s.dir / "d" / "mc_custom").string() +
                   "' --models bd,ss --no-plots --quiet --out '" + (s.dir / "e").string() + "'");
    INFO(from_dir.err);
    REQUIRE(from_dir.status == 0);
    const auto summary_e = nlohmann::json::parse(ReadFile(s.dir / "e" / "summary.json"));
    CHECK(Rows(summary_e) == Rows(summary_a));
}

TEST_CASE("compare rejects bad options with exit status 2 and names the option", "[cli][compare]") {
    Scratch s;
    const std::string out = " --out '" + (s.dir / "out").string() + "' --cache-dir '" +
                            (s.dir / "cache").string() + "'";
    const std::string medium = "--mua 0.05 --mus 1 --quiet --no-plots";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {medium + " --r-range 5,1", "--r-range"},
        {medium + " --r-range 0.1", "--r-range"},
        {medium + " --models bd,nosuchmodel", "--models"},
        {medium + " --models bd,bd", "--models"},
        {medium + " --photons 0", "--photons"},
        {medium + " --photons 1e5x", "--photons"},
        {medium + " --bins 1", "--bins"},
        {medium + " --r-min-mfp 30", "--r-min-mfp"},
        {medium + " --max-mc-rel-stderr -1", "--max-mc-rel-stderr"},
        {medium + " --threads -2", "--threads"},
        {medium + " --plot-size 800", "--plot-size"},
        {medium + " --plot-size 10x600", "--plot-size"},
        {"--mua -1 --mus 1 --quiet", "--mua"},
        {"--material nosuchmaterial --quiet", "--material"},
        {"--quiet", "--mc"},
        {"--mc '" + (s.dir / "missing").string() + "' --quiet", (s.dir / "missing").string()},
        {"--mc '" + (s.dir / "missing").string() + "' --mua 0.05 --mus 1", "--mc"},
        {"--mc '" + (s.dir / "missing").string() + "' --photons 10", "--photons"},
        {medium + " --no-such-option", "--no-such-option"},
        {medium + " --incidence-angle 90", "--incidence-angle"},
        {medium + " --incidence-angle -5", "--incidence-angle"},
        {medium + " --incidence-angle 30 --xy-bins 1", "--xy-bins"},
        {medium + " --incidence-angle 30 --xy-half-width-mfp 0", "--xy-half-width-mfp"},
        {medium + " --xy-bins 10", "--xy-bins"},
    };
    for (const auto& [args, named] : cases) {
        CAPTURE(args);
        const CliResult r = Run(s, args + out);
        CHECK(r.status == 2);
        CHECK(r.err.find(named) != std::string::npos);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one line
        CHECK_FALSE(fs::exists(s.dir / "out"));                    // nothing written
        CHECK_FALSE(fs::exists(s.dir / "cache"));
    }
    // An output directory that cannot be created is named too.
    fs::create_directories(s.dir / "file_parent");
    std::ofstream(s.dir / "file_parent" / "plain_file") << "x";
    const CliResult r =
        Run(s, medium + " --out '" + (s.dir / "file_parent" / "plain_file" / "sub").string() + "'");
    CHECK(r.status == 2);
    CHECK(r.err.find("--out") != std::string::npos);
}

TEST_CASE("compare --incidence-angle compares every model with the MC's Rd(x, y) map",
          "[cli][compare][oblique]") {
    Scratch s;
    const CliResult r =
        Run(s,
            "--mua 0.05 --mus 1 --eta 1.3 --photons 20000 --bins 30 --models bd,dirpole,ss "
            "--incidence-angle 60 --xy-bins 10 --xy-half-width-mfp 5 --no-plots --quiet "
            "--cache-dir '" +
                (s.dir / "cache").string() + "' --out '" + (s.dir / "out").string() + "'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    const std::string report = ReadFile(s.dir / "out" / "oblique.md");
    CHECK(report.find("theta_i = 60 deg") != std::string::npos);
    // dirpole is evaluated with its direction dependence, bd at the distance; the single-
    // scattering row has no oblique form and is left out.
    CHECK(report.find("| dirpole | total | yes |") != std::string::npos);
    CHECK(report.find("| bd | multiple | no |") != std::string::npos);
    CHECK(report.find("| bd@total | total | no |") != std::string::npos);
    CHECK(report.find("| ss |") == std::string::npos);
    CHECK(r.out.find(" at theta_i = 60 deg") != std::string::npos);
    // The map: 10 x 10 cells with the MC and one column per model; the cut: 10 rows.
    const std::string slug = "mua0.05_mus1";
    std::string map_name, cut_name;
    for (const auto& entry : fs::directory_iterator(s.dir / "out")) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("oblique_map_", 0) == 0) map_name = name;
        if (name.rfind("oblique_cut_", 0) == 0) cut_name = name;
    }
    REQUIRE_FALSE(map_name.empty());
    REQUIRE_FALSE(cut_name.empty());
    auto data_lines = [&](const std::string& name, std::string& header) {
        std::istringstream in(ReadFile(s.dir / "out" / name));
        std::string line;
        int rows = -1;
        while (std::getline(in, line)) {
            if (line.empty() || line[0] == '#') continue;
            if (rows++ < 0) header = line;
        }
        return rows;
    };
    std::string header;
    CHECK(data_lines(map_name, header) == 100);
    CHECK(header == "x_lo,x_hi,y_lo,y_hi,mc,mc_stderr,mc_multiple,mc_multiple_stderr,bd,dirpole");
    CHECK(data_lines(cut_name, header) == 10);
    CHECK(header == "x_lo,x_hi,x_mid,mc,mc_stderr,mc_multiple,mc_multiple_stderr,bd,dirpole");
    // A normal run (no --incidence-angle) writes no oblique files.
    const CliResult normal = Run(s, kMedium + " --cache-dir '" + (s.dir / "cache").string() +
                                        "' --out '" + (s.dir / "normal").string() + "'");
    REQUIRE(normal.status == 0);
    CHECK_FALSE(fs::exists(s.dir / "normal" / "oblique.md"));
}

// Issue 26: `compare --incidence-angle` alone pairs like with like, as `sweep --incidence-angle`
// does (docs/rendering.md#like-for-like-pairs): it turns the multiply scattered map on, compares
// the multiple-scattering row bd with it and bd@total with the whole map. At albedo 0.5 single
// scattering is a large share of the light, so bd misses it against the whole map: the total
// error against the whole map is below the one against the multiple map (exactly: the same
// model power over more MC power), and the L1 larger (the shipped table at 60 degrees,
// eta 1.3: 0.55 against 0.81, at 10^6 photons).
TEST_CASE("compare --incidence-angle pairs a multiple-scattering row with the multiple map",
          "[cli][compare][oblique]") {
    Scratch s;
    const CliResult r =
        Run(s,
            "--mua 0.5 --mus 0.5 --eta 1.3 --photons 40000 --bins 30 --models bd,dirpole "
            "--incidence-angle 60 --xy-bins 20 --xy-half-width-mfp 4 --no-plots --quiet "
            "--cache-dir '" +
                (s.dir / "cache").string() + "' --out '" + (s.dir / "out").string() + "'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    const std::string report = ReadFile(s.dir / "out" / "oblique.md");
    CAPTURE(report);
    // The row's cells: | id | MC light | dir | total err | L1 | ...
    auto cells = [&](const std::string& head) {
        const std::size_t at = report.find("| " + head + " |");
        REQUIRE(at != std::string::npos);
        std::vector<std::string> out;
        std::istringstream line(report.substr(at + 1, report.find('\n', at) - at - 1));
        std::string cell;
        while (std::getline(line, cell, '|')) {
            const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
            out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
        }
        return out;
    };
    const std::vector<std::string> m = cells("bd"), t = cells("bd@total"), d = cells("dirpole");
    REQUIRE(m.size() >= 5);
    REQUIRE(t.size() >= 5);
    CHECK(m[1] == "multiple");
    CHECK(t[1] == "total");
    CHECK(d[1] == "total");
    auto percent = [](const std::string& v) { return std::stod(v.substr(0, v.size() - 1)); };
    const double total_err_m = percent(m[3]), total_err_t = percent(t[3]);
    const double l1_m = percent(m[4]), l1_t = percent(t[4]);
    CAPTURE(total_err_m, total_err_t, l1_m, l1_t);
    CHECK(total_err_t < total_err_m);  // exact: sum M / sum R_total <= sum M / sum R_multiple
    CHECK(total_err_t < -30.0);        // the singly scattered share is large
    CHECK(l1_t > l1_m + 10.0);
    // The run kept both maps: the map CSV has the multiply scattered one, never above the total.
    std::string map_name;
    for (const auto& entry : fs::directory_iterator(s.dir / "out"))
        if (entry.path().filename().string().rfind("oblique_map_", 0) == 0)
            map_name = entry.path().filename().string();
    REQUIRE_FALSE(map_name.empty());
    std::istringstream in(ReadFile(s.dir / "out" / map_name));
    std::string line;
    int rows = 0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
        std::vector<double> v;
        std::istringstream fields(line);
        std::string f;
        while (std::getline(fields, f, ',')) v.push_back(std::stod(f));
        REQUIRE(v.size() ==
                10);  // x_lo,x_hi,y_lo,y_hi,mc,mc_stderr,mc_multiple,.._stderr,bd,dirpole
        CHECK(v[6] <= v[4]);
        ++rows;
    }
    CHECK(rows == 400);
}
