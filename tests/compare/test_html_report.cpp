// report.html from a report's Markdown (compare/html_report.h): cmark-gfm's rendering, GitHub's
// heading anchors, the embedded images and the safe handling of raw HTML.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "compare/html_report.h"

namespace fs = std::filesystem;
using sssval::HeadingAnchor;
using sssval::MarkdownToHtmlReport;

namespace {

bool Contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("HeadingAnchor follows GitHub's rule (the one scripts/check_doc_links.py checks)") {
    CHECK(HeadingAnchor("Per model: subsurface = sss + single") ==
          "per-model-subsurface--sss--single");
    CHECK(HeadingAnchor("skin1:R") == "skin1r");
    CHECK(HeadingAnchor("  Front-lit and back-lit parts ") == "front-lit-and-back-lit-parts");
    // '.' and the en dash go, a non-ASCII letter stays.
    CHECK(HeadingAnchor("Reflectance Rd(r) over 0.1\u20132 mfp") == "reflectance-rdr-over-012-mfp");
    CHECK(HeadingAnchor("\u03c3 \u00b1 s") == "\u03c3--s");
}

TEST_CASE("MarkdownToHtmlReport: tables, anchors, contents, embedded PNGs, no raw HTML") {
    const fs::path dir = fs::temp_directory_path() / "sssval_test_html_report";
    fs::remove_all(dir);
    fs::create_directories(dir / "bd");
    // Not a whole PNG: the signature and two bytes, enough to check the encoding by hand
    // (RFC 4648: 89 50 4E 47 0D 0A 1A 0A 58 59 -> "iVBORw0KGgpYWQ==").
    std::ofstream(dir / "bd" / "strip.png", std::ios::binary) << "\x89PNG\r\n\x1a\nXY";
    const std::string markdown =
        "# Render validation: `disc`\n\n## Per model\n\n| model | bias % |\n|---|---|\n"
        "| bd | -38.1 |\n| qd | -44.1 |\n\n## Per model\n\n![bd](bd/strip.png)\n"
        "![gone](bd/missing.png)\n\n<script>alert('x')</script>\n\nname <b>bold</b>\n";
    const sssval::HtmlReportResult r = MarkdownToHtmlReport(markdown, dir.string(), "a <title>");
    const std::string& h = r.html;
    CHECK(h.rfind("<!DOCTYPE html>", 0) == 0);
    CHECK(Contains(h, "<title>a &lt;title&gt;</title>"));
    CHECK(Contains(h, "<thead>"));
    CHECK(Contains(h, "<td>-44.1</td>"));
    // Repeated headings are numbered as GitHub numbers them; the contents link to both.
    CHECK(Contains(h, "<h2 id=\"per-model\">"));
    CHECK(Contains(h, "<h2 id=\"per-model-1\">"));
    CHECK(Contains(h, "<a href=\"#per-model-1\">"));
    CHECK(Contains(h, "<h1 id=\"render-validation-disc\">"));
    CHECK(Contains(h, "src=\"data:image/png;base64,iVBORw0KGgpYWQ==\""));
    CHECK(r.images_embedded == 1);
    CHECK(r.images_missing == 1);
    CHECK(Contains(h, "src=\"bd/missing.png\""));
    // Raw HTML from the Markdown never becomes markup (names in reports are the user's).
    CHECK_FALSE(Contains(h, "alert('x')"));
    CHECK_FALSE(Contains(h, "<b>bold</b>"));
    // The page refers to nothing outside itself.
    CHECK_FALSE(Contains(h, "http://"));
    CHECK_FALSE(Contains(h, "https://"));
    fs::remove_all(dir);
}
