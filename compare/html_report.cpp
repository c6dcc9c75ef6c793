#include "compare/html_report.h"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "compare/markup_escape.h"
#include "core/atomic_file.h"

namespace sssval {
namespace {

namespace fs = std::filesystem;

// GitHub-flavoured Markdown to HTML fragment, raw HTML omitted (cmark-gfm's default is safe).
std::string RenderMarkdown(std::string_view markdown) {
    cmark_gfm_core_extensions_ensure_registered();
    std::unique_ptr<cmark_parser, decltype(&cmark_parser_free)> parser(
        cmark_parser_new(CMARK_OPT_DEFAULT), &cmark_parser_free);
    cmark_syntax_extension* table = cmark_find_syntax_extension("table");
    if (table == nullptr) throw std::logic_error("cmark-gfm has no table extension");
    cmark_parser_attach_syntax_extension(parser.get(), table);
    cmark_parser_feed(parser.get(), markdown.data(), markdown.size());
    std::unique_ptr<cmark_node, decltype(&cmark_node_free)> document(
        cmark_parser_finish(parser.get()), &cmark_node_free);
    char* html = cmark_render_html(document.get(), CMARK_OPT_DEFAULT,
                                   cmark_parser_get_syntax_extensions(parser.get()));
    std::string out(html);
    cmark_get_default_mem_allocator()->free(html);
    return out;
}

// The text of an HTML fragment: tags dropped, the entities cmark writes decoded.
std::string TextOf(std::string_view html) {
    std::string text;
    bool in_tag = false;
    for (const char c : html) {
        if (c == '<')
            in_tag = true;
        else if (c == '>')
            in_tag = false;
        else if (!in_tag)
            text += c;
    }
    static const std::pair<std::string_view, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&#39;", '\''}};
    std::string out;
    for (size_t i = 0; i < text.size();) {
        bool replaced = false;
        for (const auto& [entity, c] : kEntities) {
            if (text.compare(i, entity.size(), entity) == 0) {
                out += c;
                i += entity.size();
                replaced = true;
                break;
            }
        }
        if (!replaced) out += text[i++];
    }
    return out;
}

std::string Base64(std::string_view bytes) {
    static constexpr char kDigits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                           (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                           static_cast<unsigned char>(bytes[i + 2]);
        out += kDigits[(v >> 18) & 63];
        out += kDigits[(v >> 12) & 63];
        out += kDigits[(v >> 6) & 63];
        out += kDigits[v & 63];
    }
    if (i < bytes.size()) {  // RFC 4648 padding of the last one or two bytes
        unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
        out += kDigits[(v >> 18) & 63];
        out += kDigits[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

// A reference the page may embed: relative, inside the report's directory, a PNG.
bool IsLocalPng(const std::string& src) {
    if (src.empty() || src.front() == '/' || src.find(':') != std::string::npos) return false;
    for (const auto& part : fs::path(src))
        if (part == "..") return false;
    return fs::path(src).extension() == ".png";
}

struct Heading {
    int level;
    std::string id;
    std::string html;  ///< its inner HTML, for the table of contents
};

// Gives every <hN> an id (GitHub's anchors, so links written for report.md work here too) and
// returns the headings in order.
std::vector<Heading> AddHeadingIds(std::string& html) {
    std::vector<Heading> headings;
    std::map<std::string, int> seen;
    size_t at = 0;
    while ((at = html.find("<h", at)) != std::string::npos) {
        if (at + 3 >= html.size() || html[at + 2] < '1' || html[at + 2] > '6' ||
            html[at + 3] != '>') {
            at += 2;
            continue;
        }
        const int level = html[at + 2] - '0';
        const std::string close = "</h" + std::string(1, html[at + 2]) + ">";
        const size_t end = html.find(close, at);
        if (end == std::string::npos) break;
        const std::string inner = html.substr(at + 4, end - at - 4);
        std::string id = HeadingAnchor(TextOf(inner));
        const int repeat = seen[id]++;
        if (repeat > 0) id.append("-").append(std::to_string(repeat));
        const std::string open = "<h" + std::to_string(level) + " id=\"" + XmlEscape(id) + "\">";
        html.replace(at, 4, open);
        headings.push_back({level, id, inner});
        at += open.size() + inner.size();
    }
    return headings;
}

std::string ReadWholeFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in.good() && !in.eof()) throw std::runtime_error("cannot read " + path.string());
    return bytes.str();
}

// Replaces <img src="X"> of local PNGs with data: URIs.
void EmbedImages(std::string& html, const fs::path& base, HtmlReportResult& result) {
    static constexpr std::string_view kSrc = "<img src=\"";
    size_t at = 0;
    while ((at = html.find(kSrc, at)) != std::string::npos) {
        const size_t begin = at + kSrc.size();
        const size_t end = html.find('"', begin);
        if (end == std::string::npos) break;
        const std::string src = TextOf(html.substr(begin, end - begin));
        std::error_code error;
        if (IsLocalPng(src) && fs::is_regular_file(base / src, error)) {
            const std::string uri = "data:image/png;base64," + Base64(ReadWholeFile(base / src));
            html.replace(begin, end - begin, uri);
            ++result.images_embedded;
            at = begin + uri.size();
        } else {
            ++result.images_missing;
            at = end;
        }
    }
}

constexpr std::string_view kStyle = R"(
body { font-family: system-ui, sans-serif; margin: 0; color: #222; background: #fff; }
nav#contents { position: fixed; top: 0; left: 0; bottom: 0; width: 16rem; overflow-y: auto;
  padding: 1rem; background: #f5f5f5; border-right: 1px solid #ddd; font-size: 0.85rem; }
nav#contents ul { padding-left: 1rem; margin: 0.2rem 0; }
main { margin-left: 18rem; padding: 1rem 2rem; max-width: 80rem; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.85rem; }
th, td { border: 1px solid #ccc; padding: 0.2rem 0.5rem; }
th { background: #eee; cursor: pointer; user-select: none; }
th[data-sort="asc"]::after { content: " \25B2"; }
th[data-sort="desc"]::after { content: " \25BC"; }
tbody tr:nth-child(even) { background: #fafafa; }
td { font-variant-numeric: tabular-nums; }
pre { background: #f5f5f5; padding: 0.6rem; overflow-x: auto; }
img { max-width: 100%; image-rendering: pixelated; }
)";

// Sorting by a column (numbers by value, the first number of a cell such as "+1.5 % ± 0.2";
// otherwise text), and the markers the browser test reads: the script ran, and how many
// images there are and how many decoded.
constexpr std::string_view kScript = R"(
(function () {
  function number(text) {
    var v = parseFloat(text.replace(/\u2212/g, '-').replace(/^[^0-9+\-.]*/, ''));
    return isNaN(v) ? null : v;
  }
  document.querySelectorAll('main table').forEach(function (table) {
    var head = table.tHead, body = table.tBodies[0];
    if (!head || !body) return;
    var cells = head.rows[0].cells;
    Array.prototype.forEach.call(cells, function (th, col) {
      th.title = 'sort by this column';
      th.addEventListener('click', function () {
        var dir = th.dataset.sort === 'asc' ? 'desc' : 'asc';
        Array.prototype.forEach.call(cells, function (c) { delete c.dataset.sort; });
        th.dataset.sort = dir;
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = a.cells[col] ? a.cells[col].textContent : '';
          var y = b.cells[col] ? b.cells[col].textContent : '';
          var nx = number(x), ny = number(y);
          var c = nx !== null && ny !== null ? nx - ny : x.localeCompare(y);
          return dir === 'asc' ? c : -c;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
    table.dataset.sortable = 'ready';
  });
  window.addEventListener('load', function () {
    var ok = 0;
    for (var i = 0; i < document.images.length; ++i)
      if (document.images[i].complete && document.images[i].naturalWidth > 0) ++ok;
    document.body.dataset.images = document.images.length;
    document.body.dataset.imagesDecoded = ok;
  });
  document.body.dataset.script = 'ran';
})();
)";

}  // namespace

std::string HeadingAnchor(std::string_view heading_text) {
    // GitHub strips the text before converting it.
    while (!heading_text.empty() && std::isspace(static_cast<unsigned char>(heading_text.front())))
        heading_text.remove_prefix(1);
    while (!heading_text.empty() && std::isspace(static_cast<unsigned char>(heading_text.back())))
        heading_text.remove_suffix(1);
    std::string out;
    for (size_t i = 0; i < heading_text.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(heading_text[i]);
        if (c >= 0x80) {
            // A UTF-8 sequence: letters and digits stay, as on GitHub; the punctuation and
            // symbols reports use (dashes, quotes, ±, ×, ·) go. Without a Unicode table this is
            // the General Punctuation block and Latin-1's symbols, which covers our headings.
            size_t length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
            length = std::min(length, heading_text.size() - i);
            unsigned code = length == 1 ? c : c & (0xFFu >> (length + 1));
            for (size_t k = 1; k < length; ++k)
                code = (code << 6) | (static_cast<unsigned char>(heading_text[i + k]) & 0x3Fu);
            const bool latin1_symbol = code >= 0xA0 && code <= 0xBF && code != 0xAA &&
                                       code != 0xB2 && code != 0xB3 && code != 0xB5 &&
                                       code != 0xB9 && code != 0xBA;
            const bool punctuation =
                (code >= 0x2000 && code <= 0x206F) || latin1_symbol || code == 0xD7 || code == 0xF7;
            if (!punctuation) out.append(heading_text.substr(i, length));
            i += length - 1;
        } else if (std::isalnum(c) || c == '_' || c == '-') {
            out += static_cast<char>(std::tolower(c));
        } else if (c == ' ') {
            out += '-';
        }
    }
    return out;
}

HtmlReportResult MarkdownToHtmlReport(std::string_view markdown, const std::string& base_dir,
                                      std::string_view title) {
    HtmlReportResult result;
    std::string body = RenderMarkdown(markdown);
    const std::vector<Heading> headings = AddHeadingIds(body);
    EmbedImages(body, fs::path(base_dir), result);

    std::ostringstream page;
    page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         << "<title>" << XmlEscape(title) << "</title>\n<style>" << kStyle << "</style>\n"
         << "</head>\n<body>\n<nav id=\"contents\">\n<strong>Contents</strong>\n<ul>\n";
    for (const Heading& h : headings) {
        if (h.level < 2 || h.level > 3) continue;
        page << "<li" << (h.level == 3 ? " style=\"margin-left:1rem\"" : "") << "><a href=\"#"
             << XmlEscape(h.id) << "\">" << h.html << "</a></li>\n";
    }
    page << "</ul>\n</nav>\n<main>\n"
         << body << "</main>\n<script>" << kScript << "</script>\n</body>\n</html>\n";
    result.html = page.str();
    return result;
}

void WriteHtmlReport(const std::string& dir, std::string_view markdown, std::string_view title) {
    const HtmlReportResult report = MarkdownToHtmlReport(markdown, dir, title);
    WriteFileAtomically((fs::path(dir) / "report.html").string(), report.html);
}

}  // namespace sssval
