// Reader of DIR/rd_xy.csv, the Rd(x, y) map of an `sssval mc` result (output.h, LoadMcXyMap).
#include <cmath>
#include <map>
#include <string_view>

#include "core/bounded_read.h"
#include "mc/run/output.h"
#include "mc/run/provenance_csv.h"

namespace sssval {
namespace {

// xy_bins is at most 10^4 per side in practice (config.cpp bounds the total); a row is under
// 200 bytes.
constexpr std::uint64_t kMaxXyCsvBytes = 4096 * kMiB;

// The edges mc/photon_record.cpp bins with: -h + i (2h / n), as mc/results.cpp writes them.
bool SameEdge(double read, double expected, double half_width) {
    return std::abs(read - expected) <= 1e-12 * half_width;
}

}  // namespace

McXyMap ParseMcXyMap(const McResultFile& result, const std::string& path,
                     const std::string& content) {
    const mc::TallyOptions& tallies = result.config.simulation.tallies;
    if (tallies.xy_bins <= 0)
        FailAtCsvLine(path, 1, "the run has no Rd(x, y) tally (tallies.xy_bins = 0)");
    McXyMap map;
    map.bins = tallies.xy_bins;
    map.half_width = tallies.xy_half_width;
    for (int i = 0; i <= map.bins; ++i)
        map.edges.push_back(-map.half_width + i * (2.0 * map.half_width / map.bins));
    // With tallies.xy_multiple the multiply scattered part follows in two more columns.
    const bool with_multiple = tallies.xy_multiple;
    const int columns = with_multiple ? 8 : 6;
    const std::string header = std::string("x_lo,x_hi,y_lo,y_hi,rd,rd_stderr") +
                               (with_multiple ? ",rd_multiple,rd_multiple_stderr" : "");
    const ProvenanceCsv csv = SplitProvenanceCsv(path, content, header);
    for (const auto& [key, expected] :
         {std::pair<std::string, std::string>{"seed", std::to_string(result.seed)},
          {"photons", std::to_string(result.photons)}}) {
        const auto it = csv.provenance.find(key);
        if (it == csv.provenance.end())
            FailAtCsvLine(path, 1, "missing provenance line \"# " + key + ":\"");
        if (it->second.first != expected)
            FailAtCsvLine(path, it->second.second,
                          key + " " + it->second.first + " differs from summary.json (" + expected +
                              "): files of different runs");
    }
    const std::size_t expected_cells = static_cast<std::size_t>(map.bins) * map.bins;
    for (std::size_t r = 0; r < csv.rows.size(); ++r) {
        const auto& [line, text] = csv.rows[r];
        // A blank last line (the file ending in an empty line) is no row.
        if (text.empty() && r + 1 == csv.rows.size()) break;
        if (map.cells.size() == expected_cells)
            FailAtCsvLine(
                path, line,
                "more than the configuration's " + std::to_string(expected_cells) + " cells");
        double v[8];
        std::string_view rest = text;
        for (int i = 0; i < columns; ++i) {
            const bool last = i + 1 == columns;
            const std::size_t comma = !last ? rest.find(',') : std::string_view::npos;
            if (!last && comma == std::string_view::npos)
                FailAtCsvLine(path, line,
                              "expected " + std::to_string(columns) + " comma-separated numbers");
            const std::string_view cell = rest.substr(0, comma);
            if (!ParseWholeDouble(cell, v[i]) || !std::isfinite(v[i]))
                FailAtCsvLine(path, line,
                              "column " + std::to_string(i + 1) + ": not a finite number: \"" +
                                  std::string(cell) + "\"");
            if (!last) rest.remove_prefix(comma + 1);
        }
        const int ix = static_cast<int>(map.cells.size() % map.bins);
        const int iy = static_cast<int>(map.cells.size() / map.bins);
        if (!SameEdge(v[0], map.edges[ix], map.half_width) ||
            !SameEdge(v[1], map.edges[ix + 1], map.half_width) ||
            !SameEdge(v[2], map.edges[iy], map.half_width) ||
            !SameEdge(v[3], map.edges[iy + 1], map.half_width))
            FailAtCsvLine(path, line,
                          "cell edges differ from the configuration's (cell ix " +
                              std::to_string(ix) + ", iy " + std::to_string(iy) + ")");
        if (!(v[4] >= 0 && v[5] >= 0)) FailAtCsvLine(path, line, "rd and rd_stderr must be >= 0");
        map.cells.push_back({v[4], v[5]});
        if (with_multiple) {
            // A part of the light in the cell: never negative, never more than all of it
            // (up to the rounding of the two written numbers).
            if (!(v[6] >= 0 && v[7] >= 0 && v[6] <= v[4] * (1 + 1e-12)))
                FailAtCsvLine(path, line, "rd_multiple must be in [0, rd], its stderr >= 0");
            map.multiple.push_back({v[6], v[7]});
        }
    }
    if (map.cells.size() != expected_cells)
        FailAtCsvLine(path, csv.lines,
                      std::to_string(map.cells.size()) + " cells, but the configuration has " +
                          std::to_string(expected_cells));
    return map;
}

McXyMap LoadMcXyMap(const McResultFile& result) {
    const std::string path = result.dir + "/rd_xy.csv";
    return ParseMcXyMap(result, path, ReadFileBounded(path, kMaxXyCsvBytes, "rd_xy.csv"));
}

}  // namespace sssval
