// The MC result reader (`sssval compare --mc DIR`): mc/run/output.h. The input is
// summary.json, then the rd.csv text after a line "#### rd.csv", then optionally tt.csv
// after "#### tt.csv" (so one input holds a whole result directory).
#include "fuzz/fuzz_target.h"
#include "mc/run/output.h"

SSSVAL_FUZZ_TARGET(mc_result) {
    const std::string_view rd_mark = "\n#### rd.csv\n", tt_mark = "\n#### tt.csv\n";
    sssval::McResultTexts texts;
    const std::size_t rd = data.find(rd_mark);
    texts.summary_json = std::string(data.substr(0, rd));
    if (rd != std::string_view::npos) {
        const std::string_view rest = data.substr(rd + rd_mark.size());
        const std::size_t tt = rest.find(tt_mark);
        texts.rd_csv = std::string(rest.substr(0, tt));
        if (tt != std::string_view::npos)
            texts.tt_csv = std::string(rest.substr(tt + tt_mark.size()));
    }
    (void)sssval::ParseMcResult("fuzz", texts);
}
