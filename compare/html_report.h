#pragma once
// report.html: the Markdown report of `compare`, `validate-render` and `validate-external` as one
// self-contained page a person opens in a browser (issue 25, part 2). The page is made from the
// same report.md text, so the two never disagree: GitHub-flavoured Markdown rendered by
// cmark-gfm (Debian's libcmark-gfm, with its table extension), the PNG images it references
// embedded as data: URIs (no file beside it needed, no network), a table of contents of its
// sections, and tables sorted by a click on a column header (a small inline script).
//
// Raw HTML in the Markdown is never passed through (cmark-gfm's safe mode): report texts carry
// names a user chose (a table's file name, a scene's), which must not become markup.

#include <string>
#include <string_view>

namespace sssval {

struct HtmlReportResult {
    std::string html;
    int images_embedded = 0;  ///< relative PNG references replaced by data: URIs
    int images_missing = 0;   ///< references left as they were (no such file under the base)
};

/// \brief The page for `markdown` (the text of a report.md) whose relative image references
///        are resolved against base_dir; `title` is the page's <title>.
/// \throws std::runtime_error when an image exists but cannot be read
HtmlReportResult MarkdownToHtmlReport(std::string_view markdown, const std::string& base_dir,
                                      std::string_view title);

/// \brief Writes DIR/report.html for the report.md text `markdown` (atomically; the images
///        it references must already be in dir).
void WriteHtmlReport(const std::string& dir, std::string_view markdown, std::string_view title);

/// \brief The anchor GitHub gives a heading's text: lowercased, every character but letters,
///        digits, '_', '-' and spaces dropped, spaces turned into '-' (non-ASCII: see the
///        definition). Repeats are numbered
///        by the caller ("-1", "-2", ...), as GitHub does.
std::string HeadingAnchor(std::string_view heading_text);

}  // namespace sssval
