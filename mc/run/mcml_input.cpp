// Reader of MCML 1.2 input files (mcml_input.h). The order of the values and the rules for
// comments and blank lines follow MCML's own reader [Wang1995, mcmlio.c: FindDataLine,
// ReadNumRuns, ReadParm]; unlike MCML, a value that does not parse, trailing garbage and a
// missing line are errors naming the line, never silently read as 0.
#include "mc/run/mcml_input.h"

#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string_view>

#include "core/bounded_read.h"
#include "core/errors.h"
#include "core/format.h"

namespace sssval {
namespace {

struct DataLine {
    int line = 0;
    std::vector<std::string> tokens;
};

// The data lines of the text: '#' starts a comment, blank lines are skipped.
std::vector<DataLine> DataLines(const std::string& text) {
    std::vector<DataLine> lines;
    std::size_t start = 0;
    int number = 0;
    while (start <= text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        ++number;
        std::string_view line(text.data() + start, end - start);
        const std::size_t hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
        DataLine data{number, {}};
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
            std::size_t j = i;
            while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
            if (j > i) data.tokens.emplace_back(line.substr(i, j - i));
            i = j;
        }
        if (!data.tokens.empty()) lines.push_back(std::move(data));
        if (end == text.size()) break;
        start = end + 1;
    }
    return lines;
}

class MciReader {
  public:
    MciReader(const std::string& text, const std::string& name)
        : name_(name), lines_(DataLines(text)) {}

    std::vector<MciRun> Read() {
        Next("the file version", 1);
        const DataLine& runs_line = Next("the number of runs", 1);
        const std::uint64_t runs = Integer(runs_line, 0, "number of runs", 1, 100'000);
        std::vector<MciRun> out;
        std::set<std::string> names;
        for (std::uint64_t i = 0; i < runs; ++i) {
            out.push_back(ReadRun(static_cast<int>(i + 1)));
            if (!names.insert(out.back().output_name).second)
                Fail(out.back().line,
                     "output file name '" + out.back().output_name + "' is used by an earlier run");
        }
        if (next_ < lines_.size())
            Fail(lines_[next_].line,
                 "unexpected data after the last of the " + std::to_string(runs) + " runs");
        return out;
    }

  private:
    [[noreturn]] void Fail(int line, const std::string& problem) const {
        throw BadInput(name_ + ":" + std::to_string(line) + ": " + problem);
    }

    // The next data line, which must hold `count` values.
    const DataLine& Next(const std::string& what, std::size_t count) {
        if (next_ >= lines_.size()) {
            const int last = lines_.empty() ? 1 : lines_.back().line;
            Fail(last, "incomplete file: missing " + what);
        }
        const DataLine& line = lines_[next_++];
        if (line.tokens.size() != count)
            Fail(line.line, "expected " + std::to_string(count) + " value" +
                                (count == 1 ? "" : "s") + " (" + what + "), found " +
                                std::to_string(line.tokens.size()));
        return line;
    }

    double Number(const DataLine& line, std::size_t i, const std::string& what) const {
        const std::string& token = line.tokens[i];
        double value = 0.0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size() || !std::isfinite(value))
            Fail(line.line, what + " '" + token + "' is not a finite number");
        return value;
    }

    std::uint64_t Integer(const DataLine& line, std::size_t i, const std::string& what,
                          std::uint64_t min, std::uint64_t max) const {
        const std::string& token = line.tokens[i];
        std::uint64_t value = 0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size())
            Fail(line.line, what + " '" + token + "' is not a whole number");
        if (value < min || value > max)
            Fail(line.line, what + " = " + token + ": must be in [" + std::to_string(min) + ", " +
                                std::to_string(max) + "]");
        return value;
    }

    double Positive(const DataLine& line, std::size_t i, const std::string& what) const {
        const double x = Number(line, i, what);
        if (!(x > 0)) Fail(line.line, what + " = " + line.tokens[i] + ": must be > 0");
        return x;
    }

    double Index(const DataLine& line, const std::string& what) const {
        const double n = Positive(line, 0, what);
        if (n < kMinIndex || n > kMaxIndex)
            Fail(line.line, what + " = " + line.tokens[0] + ": must lie in [1e-3, 1e3]");
        return n;
    }

    MciRun ReadRun(int run) {
        const std::string in_run = " of run " + std::to_string(run);
        MciRun r;
        const DataLine& name = Next("output file name and A|B" + in_run, 2);
        r.line = name.line;
        r.output_name = name.tokens[0];
        // The .mco is written under --out: a name with a directory part (absolute, or with
        // "..") would write, or replace, a file anywhere.
        if (r.output_name.find('/') != std::string::npos || r.output_name == "." ||
            r.output_name == "..")
            Fail(name.line, "output file name '" + r.output_name +
                                "': must be a file name without a directory part (the file "
                                "is written in --out)");
        const std::string& flag = name.tokens[1];
        if (flag != "A" && flag != "a" && flag != "B" && flag != "b")
            Fail(name.line, "file format '" + flag + "': use A (ASCII) or B (binary)");
        r.format = static_cast<char>(std::toupper(static_cast<unsigned char>(flag[0])));
        r.photons = Integer(Next("number of photons" + in_run, 1), 0, "number of photons", 1,
                            mc::kMaxPhotons - 1);
        const DataLine& grid = Next("dz dr" + in_run, 2);
        r.dz_cm = Positive(grid, 0, "dz");
        r.dr_cm = Positive(grid, 1, "dr");
        const DataLine& counts = Next("nz nr na" + in_run, 3);
        // MCML keeps them in C shorts.
        r.nz = static_cast<int>(Integer(counts, 0, "nz", 1, 32767));
        r.nr = static_cast<int>(Integer(counts, 1, "nr", 1, 32767));
        r.na = static_cast<int>(Integer(counts, 2, "na", 1, 32767));
        const DataLine& layer_count = Next("number of layers" + in_run, 1);
        const auto layers = static_cast<std::size_t>(
            Integer(layer_count, 0, "number of layers", 1, mc::kMaxLayers));
        r.n_above = Index(Next("n of the medium above" + in_run, 1), "n above");
        for (std::size_t i = 0; i < layers; ++i) {
            const std::string label = "layer " + std::to_string(i + 1);
            const DataLine& l = Next("n mua mus g d of " + label + in_run, 5);
            MciLayer layer;
            layer.n = Positive(l, 0, label + " n");
            if (layer.n < kMinIndex || layer.n > kMaxIndex)
                Fail(l.line, label + " n = " + l.tokens[0] + ": must lie in [1e-3, 1e3]");
            layer.mua = Number(l, 1, label + " mua");
            layer.mus = Number(l, 2, label + " mus");
            layer.g = Number(l, 3, label + " g");
            layer.d = Positive(l, 4, label + " d");
            if (layer.mua < 0) Fail(l.line, label + " mua = " + l.tokens[1] + ": must be >= 0");
            if (layer.mus < 0) Fail(l.line, label + " mus = " + l.tokens[2] + ": must be >= 0");
            // MCML accepts g in [0, 1]; g = 1 is a delta function, not a phase function here.
            if (!(layer.g >= 0 && layer.g < 1))
                Fail(l.line, label + " g = " + l.tokens[3] + ": must be in [0, 1)");
            if ((layer.mua + layer.mus) / 10.0 > kMaxCoefficient)
                Fail(l.line, label + ": mua + mus exceeds the documented range (1e7 cm^-1)");
            r.layers.push_back(layer);
        }
        const DataLine& below = Next("n of the medium below" + in_run, 1);
        r.n_below = Index(below, "n below");
        Convert(r, below.line);
        return r;
    }

    // cm -> mm: lengths x 10, coefficients / 10 (docs/design.md#conventions: one length unit, mm).
    void Convert(MciRun& r, int last_line) const {
        mc::SimulationConfig& sim = r.config.simulation;
        sim.stack.n_above = r.n_above;
        sim.stack.n_below = r.n_below;
        for (const MciLayer& l : r.layers) {
            mc::Layer layer;
            layer.n = l.n;
            layer.sigma_a = l.mua / 10.0;
            layer.sigma_s = l.mus / 10.0;
            layer.g = l.g;
            layer.thickness = l.d * 10.0;
            sim.stack.layers.push_back(layer);
        }
        mc::TallyOptions& t = sim.tallies;
        t.radial.bins = r.nr;
        t.radial.log_spacing = false;
        t.radial.r_max = r.nr * (r.dr_cm * 10.0);
        t.z_bins = r.nz;
        t.dz = r.dz_cm * 10.0;
        t.alpha_bins = r.na;
        r.config.photons = r.photons;
        try {
            ValidateMcConfig(r.config);
        } catch (const BadInput& e) {
            Fail(last_line, std::string("run ending here: ") + e.what());
        }
    }

    std::string name_;
    std::vector<DataLine> lines_;
    std::size_t next_ = 0;
};

}  // namespace

std::vector<MciRun> ParseMci(const std::string& text, const std::string& name) {
    return MciReader(text, name).Read();
}

std::vector<MciRun> LoadMci(const std::string& path) {
    return ParseMci(ReadFileBounded(path, 16 * kMiB, "MCML input"), path);
}

}  // namespace sssval
