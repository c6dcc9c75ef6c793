// gnuplot plots of a comparison; see plots.h.
#include "compare/plots.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "compare/report.h"

extern char** environ;

namespace sssval {
namespace {

namespace fs = std::filesystem;

// Runs gnuplot with the given arguments, stdin from /dev/null and stdout + stderr into log.
// Returns the exit status, or -1 when it could not be started or was killed.
int RunGnuplot(const std::vector<std::string>& args, const std::string& log) {
    std::vector<char*> argv;
    std::string program = "gnuplot";
    argv.push_back(program.data());
    std::vector<std::string> copies = args;
    for (std::string& a : copies) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    pid_t pid = 0;
    const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return -1;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadText(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// Removes a directory tree on scope exit (the temporary plot directory).
struct RemoveOnExit {
    fs::path dir;
    ~RemoveOnExit() {
        std::error_code ignored;
        fs::remove_all(dir, ignored);
    }
};

// One colour per model, the same in every panel and plot.
const char* ModelColour(const std::string& model) {
    static const std::map<std::string, const char*> kColours = {
        {"dipole", "#1f77b4"},    {"bd", "#ff7f0e"},  {"qd", "#2ca02c"},
        {"multipole", "#d62728"}, {"pbd", "#9467bd"}, {"burley", "#8c564b"},
        {"ss", "#e377c2"},        {"ext", "#17becf"}, {"burley-bd", "#bcbd22"},
        {"ss-exact", "#7f7f7f"}};
    const auto it = kColours.find(model);
    return it == kColours.end() ? "#555555" : it->second;
}

// gnuplot string literal in double quotes.
std::string Quote(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string Value(double v) {
    if (!std::isfinite(v)) return "?";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

// Data file columns: 1 r_mid, 2/3 MC total mean/stderr, 4/5 multiple, 6/7 single, then per
// row k (0-based) 8 + 2k the model's bin average and 9 + 2k its relative error where the MC
// resolves the bin. "?" marks a missing value (gnuplot skips it).
void WriteData(const MediumComparison& m, const fs::path& path) {
    std::ofstream out(path);
    const double mfp = m.MeanFreePath();
    const RadialRange range{m.options.range_mfp.min * mfp, m.options.range_mfp.max * mfp};
    const auto& total = m.mc.rd;
    for (size_t i = 0; i < total.size(); ++i) {
        if (!range.Contains(total[i].Mid())) continue;
        out << Value(total[i].Mid());
        for (const auto* tally : {&m.mc.rd, &m.mc.rd_multiple, &m.mc.rd_single}) {
            const bool have = i < tally->size();
            out << ' ' << (have ? Value((*tally)[i].mean) : "?") << ' '
                << (have ? Value((*tally)[i].std_error) : "?");
        }
        for (const RowComparison& row : m.rows) {
            const auto& bins = row.reflectance.bins;
            if (!row.error.empty() || i >= bins.size()) {
                out << " ? ?";
                continue;
            }
            const BinComparison& b = bins[i];
            const bool resolved =
                b.rel_error && b.mc.std_error <= m.options.max_mc_rel_stderr * std::abs(b.mc.mean);
            out << ' ' << Value(b.model) << ' ' << (resolved ? Value(*b.rel_error) : "?");
        }
        out << '\n';
    }
}

// The three panels of each plot: a model alone against the MC total (the thesis's use of the
// dipole, and the total-light models), a model plus the single-scattering term against the MC
// total (and ss against the MC single part), and a model against the MC multiple part.
constexpr int kPanels = 3;
int Panel(const Pairing& p) {
    if (p.tally == McTally::kMultiple) return 2;
    return p.models.size() > 1 || p.tally == McTally::kSingle ? 1 : 0;
}
bool PanelUsesMcMultiple(int panel) {
    return panel == 2;
}

std::string Style(const RowComparison& row) {
    const Pairing& p = row.pairing;
    std::string style = "lw 2 lc rgb " + Quote(ModelColour(p.models.front()->name));
    // The semi-infinite multipole is the dipole: dashed, so the dipole under it shows.
    if (p.models.front()->name == "multipole") style += " dt 4";
    if (p.tally == McTally::kSingle) style += " dt 3";
    return style;
}

// The range of r R(r) an Rd panel shows: the MC tally of the panel (which decides the decades
// a reader needs) and the models, within a factor of a few.
std::pair<double, double> PanelRange(const MediumComparison& m, int panel) {
    const double mfp = m.MeanFreePath();
    const RadialRange range{m.options.range_mfp.min * mfp, m.options.range_mfp.max * mfp};
    const std::vector<McBin>& mc = PanelUsesMcMultiple(panel) ? m.mc.rd_multiple : m.mc.rd;
    double lo = kInfinity, hi = 0.0;
    for (const McBin& b : mc) {
        if (!range.Contains(b.Mid()) || !(b.mean > 0)) continue;
        lo = std::min(lo, b.Mid() * b.mean);
        hi = std::max(hi, b.Mid() * b.mean);
    }
    for (const RowComparison& row : m.rows)
        if (Panel(row.pairing) == panel && row.pairing.tally != McTally::kSingle)
            for (const BinComparison& b : row.reflectance.bins)
                if (range.Contains(b.mc.Mid())) hi = std::max(hi, b.mc.Mid() * b.model);
    if (!(hi > 0) || !(lo < hi)) return {0.0, 0.0};
    return {0.3 * lo, 2.0 * hi};
}

std::string RangeCommand(const char* axis, std::pair<double, double> range) {
    if (!(range.second > range.first && range.first > 0))
        return std::string("set ") + axis + "range [*:*]\n";
    return std::string("set ") + axis + "range [" + Value(range.first) + ":" + Value(range.second) +
           "]\n";
}

std::string Header(const MediumComparison& m, const std::string& terminal,
                   const PlotOptions& options, const std::string& output) {
    const OpticalParams& p = m.params;
    char title[512];
    std::snprintf(
        title, sizeof title,
        "%s: sigma_a = %.4g /mm, sigma_s' = %.4g /mm, g = %.3g, eta = %.4g, %s "
        "(1 mfp = %.4g mm); MC %llu photons",
        m.name.c_str(), p.sigma_a, p.SigmaSReduced(), p.g, p.eta,
        p.IsSemiInfinite() ? "semi-infinite" : ("slab " + Value(p.thickness) + " mm").c_str(),
        m.MeanFreePath(), static_cast<unsigned long long>(m.mc.photons));
    std::ostringstream s;
    s << "set encoding utf8\n"
      << "set terminal " << terminal << " size " << options.width << ',' << options.height
      << (terminal == "pngcairo" ? " font \"sans,10\"" : "") << "\n"
      << "set output " << Quote(output) << "\n"
      << "set termoption noenhanced\n"
      << "set datafile missing \"?\"\n"
      << "set multiplot layout 1," << kPanels << " title " << Quote(title) << "\n"
      << "set logscale x\nset grid\nset xlabel \"r (mm)\"\n"
      << "set format x \"%g\"\n";
    const double mfp = m.MeanFreePath();
    double x_lo = kInfinity, x_hi = 0.0;
    for (const McBin& b : m.mc.rd)
        if (b.Mid() >= m.options.range_mfp.min * mfp && b.Mid() < m.options.range_mfp.max * mfp) {
            x_lo = std::min(x_lo, b.r_lo);
            x_hi = std::max(x_hi, b.r_hi);
        }
    s << RangeCommand("x", {x_lo, x_hi});
    for (double edge : {kNearBandEndMfp, kFarBandStartMfp}) {
        const double r = edge * mfp;
        if (r <= m.options.range_mfp.min * mfp || r >= m.options.range_mfp.max * mfp) continue;
        s << "set arrow from " << Value(r) << ", graph 0 to " << Value(r)
          << ", graph 1 nohead dt 3 lc rgb \"#888888\"\n"
          << "set label " << Quote(Value(edge) + " mfp") << " at " << Value(r)
          << ", graph 0.97 offset 0.5,0 textcolor rgb \"#666666\"\n";
    }
    return s.str();
}

const char* kPanelTitles[kPanels] = {"model alone vs MC total",
                                     "model + ss vs MC total (ss vs MC single)",
                                     "model vs MC multiply scattered"};

std::string RdScript(const MediumComparison& m, const std::string& data, const std::string& head) {
    std::ostringstream s;
    s << head << "set logscale y\nset format y \"1e%T\"\nset ylabel \"r Rd(r) (1/mm)\"\n"
      << "set key left bottom\n";
    for (int panel = 0; panel < kPanels; ++panel) {
        s << "set title " << Quote(kPanelTitles[panel]) << "\n"
          << RangeCommand("y", PanelRange(m, panel));
        const int mc_column = PanelUsesMcMultiple(panel) ? 4 : 2;
        s << "plot " << Quote(data) << " using 1:($1*$" << mc_column << "):($1*$" << mc_column + 1
          << ") with yerrorbars pt 7 ps 0.4 lc rgb \"black\" title "
          << Quote(PanelUsesMcMultiple(panel) ? "MC multiple" : "MC total");
        if (panel == 1)
            s << ", '' using 1:($1*$6):($1*$7) with yerrorbars pt 6 ps 0.4 lc rgb \"#777777\" "
                 "title \"MC single\"";
        for (size_t k = 0; k < m.rows.size(); ++k) {
            const RowComparison& row = m.rows[k];
            if (Panel(row.pairing) != panel || !row.error.empty()) continue;
            s << ", '' using 1:($1*$" << 8 + 2 * k << ") with lines " << Style(row) << " title "
              << Quote(row.pairing.id);
        }
        s << "\n";
    }
    s << "unset multiplot\n";
    return s.str();
}

std::string RelErrScript(const MediumComparison& m, const std::string& data,
                         const std::string& head) {
    std::ostringstream s;
    s << head << "set ylabel \"(model - MC) / MC (%)\"\nset yrange [-60<*:*<60]\n"
      << "set key outside bottom center horizontal maxrows 3\nset bmargin 9\n";
    for (int panel = 0; panel < kPanels; ++panel) {
        s << "set title " << Quote(kPanelTitles[panel]) << "\n";
        const int mc_column = PanelUsesMcMultiple(panel) ? 4 : 2;
        // The +-2 sigma band of the MC tally this panel's rows are compared against.
        s << "plot " << Quote(data) << " using 1:(-200*$" << mc_column + 1 << "/$" << mc_column
          << "):(200*$" << mc_column + 1 << "/$" << mc_column
          << ") with filledcurves fc rgb \"#bbbbbb\" fs solid 0.6 noborder title "
          << Quote(PanelUsesMcMultiple(panel) ? "MC multiple ±2σ" : "MC total ±2σ")
          << ", 0 with lines lc rgb \"black\" lw 1 notitle";
        for (size_t k = 0; k < m.rows.size(); ++k) {
            const RowComparison& row = m.rows[k];
            if (Panel(row.pairing) != panel || !row.error.empty()) continue;
            s << ", '' using 1:(100*$" << 9 + 2 * k << ") with linespoints pt 7 ps 0.3 "
              << Style(row) << " title " << Quote(row.pairing.id);
        }
        s << "\n";
    }
    s << "unset multiplot\n";
    return s.str();
}

}  // namespace

std::string GnuplotPngTerminal() {
    static const std::string terminal = [] {
        char name[] = "/tmp/sssval-gnuplot-XXXXXX";
        const int fd = mkstemp(name);
        if (fd < 0) return std::string();
        close(fd);
        const int status = RunGnuplot({"-e", "set terminal"}, name);
        const std::string text = ReadText(name);
        std::remove(name);
        if (status != 0) return std::string();
        if (text.find("pngcairo") != std::string::npos) return std::string("pngcairo");
        if (text.find(" png ") != std::string::npos) return std::string("png");
        return std::string();
    }();
    return terminal;
}

std::vector<std::string> WriteComparisonPlots(const MediumComparison& medium,
                                              const std::string& out_dir,
                                              const PlotOptions& options) {
    const std::string terminal = GnuplotPngTerminal();
    if (terminal.empty())
        throw std::runtime_error(
            "plots need gnuplot with a PNG terminal (Debian: gnuplot-nox); "
            "use --no-plots to skip them");
    std::string pattern = (fs::path(out_dir) / ".plots.XXXXXX").string();
    if (!mkdtemp(pattern.data()))
        throw std::runtime_error("cannot create a temporary directory in '" + out_dir + "'");
    const RemoveOnExit cleanup{pattern};
    const fs::path tmp(pattern);
    const std::string slug = Slug(medium.name);
    const fs::path data = tmp / "profile.dat";
    WriteData(medium, data);

    const std::vector<std::pair<std::string, bool>> plots = {{"rd_" + slug + ".png", false},
                                                             {"relerr_" + slug + ".png", true}};
    std::vector<std::string> written;
    for (const auto& [name, relative] : plots) {
        const fs::path png = tmp / name, script = tmp / (name + ".gp"), log = tmp / "gnuplot.log";
        const std::string head = Header(medium, terminal, options, png.string());
        std::ofstream(script) << (relative ? RelErrScript(medium, data.string(), head)
                                           : RdScript(medium, data.string(), head));
        const int status = RunGnuplot({script.string()}, log.string());
        if (status != 0 || !fs::exists(png) || fs::file_size(png) == 0)
            throw std::runtime_error("gnuplot failed on " + name + ": " + ReadText(log));
        std::error_code error;
        fs::rename(png, fs::path(out_dir) / name, error);
        if (error) throw std::runtime_error("cannot write " + name + ": " + error.message());
        written.push_back(name);
    }
    return written;
}

}  // namespace sssval
